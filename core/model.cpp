#include "core/model.hpp"

#include <algorithm>
#include <cmath>

namespace pw {

Model make_model(const Design& d) {
  Model mo{};
  mo.design = d;
  mo.h = d.pipe_radius - d.d;                       // (3.1)
  mo.a2 = d.a2 ? *d.a2 : 0.5 * d.l2;                // 1°: link 2 a uniform rod
  mo.b2 = d.b2 ? *d.b2 : 0.0;
  mo.I2 = d.I2 ? *d.I2 : d.m2 * d.l2 * d.l2 / 3.0;
  switch (d.lift_rule) {
    case LiftRule::HalfMinClearance: mo.lift = 0.5 * std::min(mo.h - d.l1, mo.h - d.l2); break;
    case LiftRule::HalfMaxClearance: mo.lift = 0.5 * std::max(mo.h - d.l1, mo.h - d.l2); break;
    case LiftRule::Fixed: mo.lift = d.lift_value; break;
  }
  mo.tau1 = d.tau_ratio;

  // Hips (1.2): legs 1,2,5,6 at x = a; 3,4,7,8 at x = b.
  for (int i = 0; i < kLegs; ++i) mo.hip_x[i] = (i == 0 || i == 1 || i == 4 || i == 5) ? d.a : d.b;

  // Gravity in S (2.10), then in each leg frame by G_i (1.1).
  const double sd = std::sin(d.inclination), cd = std::cos(d.inclination);
  const double sa = std::sin(d.roll), ca = std::cos(d.roll);
  const double gx = -d.g * sd, gy = -d.g * ca * cd, gz = d.g * sa * cd;
  for (int i = 0; i < kLegs; ++i) {
    double yi = 0.0;
    switch (i) {
      case 0: case 2: yi = gy; break;    // G1 = G3 = I
      case 1: case 3: yi = -gy; break;   // G2 = G4 = diag(1, -1, -1)
      case 4: case 6: yi = -gz; break;   // G5 = G7: y5 = -z
      case 5: case 7: yi = gz; break;    // G6 = G8: y6 = z
    }
    mo.g_leg[i] = {gx, yi};
  }
  // Legs of a pair mirror each other: the speed limit's coefficient pass relies on it.
  for (int i = 0; i < kLegs; i += 2) mo.g_leg[i + 1][1] = -mo.g_leg[i][1];

  mo.P = (d.m + 8.0 * (d.m1 + d.m2)) * d.g;
  mo.sin_delta = sd;
  mo.cos_delta = cd;
  // Plane 2 uses alpha - pi/2 (section 4): sin(alpha - pi/2) = -cos alpha, cos(alpha - pi/2) = sin alpha.
  mo.sin_alpha_plane = {sa, -ca};
  mo.cos_alpha_plane = {ca, sa};
  return mo;
}

}  // namespace pw
