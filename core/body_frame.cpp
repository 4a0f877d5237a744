#include "core/body_frame.hpp"

#include <cmath>

#include "core/kinematics.hpp"

namespace pw {
namespace {

// (1.1): G1 = G3 = I, G2 = G4 = diag(1, -1, -1), G5 = G7: y5 = -z, z5 = y; G6 = G8: y6 = z, z6 = -y.
constexpr Rotation kIdentity{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
constexpr Rotation kG24{{{1, 0, 0}, {0, -1, 0}, {0, 0, -1}}};
constexpr Rotation kG57{{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}};
constexpr Rotation kG68{{{1, 0, 0}, {0, 0, 1}, {0, -1, 0}}};
constexpr std::array<Rotation, kLegs> kG{kIdentity, kG24, kIdentity, kG24, kG57, kG68, kG57, kG68};

}  // namespace

const Rotation& leg_rotation(int leg) { return kG[std::size_t(leg)]; }

Vec3 hip_position(const Model& model, int leg) {
  // (1.2): legs 1, 2 at y = -+d; 3, 4 likewise at the rear; 5, 6 at z = +-d; 7, 8 at the rear.
  const double d = model.design.d, x = model.hip_x[std::size_t(leg)];
  switch (leg) {
    case 0: case 2: return {x, -d, 0.0};
    case 1: case 3: return {x, d, 0.0};
    case 4: case 6: return {x, 0.0, d};
    default: return {x, 0.0, -d};
  }
}

Vec3 leg_to_body(const Model& model, int leg, double x, double y) {
  const Rotation& G = leg_rotation(leg);
  Vec3 r = hip_position(model, leg);
  for (int k = 0; k < 3; ++k) r[std::size_t(k)] += G[0][std::size_t(k)] * x + G[1][std::size_t(k)] * y;  // G^T (x, y, 0)
  return r;
}

LegPoints leg_points(const Model& model, int leg, double q1, double q2) {
  const FootXY foot = forward_kinematics({model.design.l1, model.design.l2}, q1, q2);  // (1.4)
  const double l1 = model.design.l1;
  return {hip_position(model, leg), leg_to_body(model, leg, l1 * std::sin(q1), -l1 * std::cos(q1)),
          leg_to_body(model, leg, foot.x, foot.y)};
}

}  // namespace pw
