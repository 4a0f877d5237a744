// pipewalker/core/model.hpp — a Design resolved into the immutable numbers the physics uses.
//
// Like Pinocchio's Model: built once per design point, read by every function, never written.
// Derived values follow the paper unless the design sets them: h = rho - d (3.1); link 2 a
// uniform rod (a2 = l2/2, b2 = 0, I2 = m2 l2^2/3); Delta = 0.5 min(h - l1, h - l2).
#pragma once

#include <array>
#include <string>

#include "core/design.hpp"

namespace pw {

struct Model {
  Design design;  // the description it was built from (solver settings included)

  // Resolved geometry and inertia [m, kg, kg m^2].
  double h;       // clearance rho - d (3.1)
  double a2, b2;  // link 2 centre of mass from the knee, in the link-2 frame
  double I2;      // link 2 about the knee axis
  double lift;    // swing height Delta (3.11)
  double tau1;    // safety interval / period

  // Per leg i = 0..7 (legs 1..8).
  std::array<double, kLegs> hip_x;                  // x of A_i in S (a or b) (1.2)
  std::array<std::array<double, 2>, kLegs> g_leg;   // gravity in leg frame i, (x_i, y_i) = G_i g (2.10)

  // Whole-robot constants.
  double P;            // total weight (m + 8(m1 + m2)) g  [N]
  double sin_delta, cos_delta;
  // Per supporting plane (0: legs 1-4, alpha; 1: legs 5-8, alpha - pi/2), (4.9)-(4.22).
  std::array<double, 2> sin_alpha_plane, cos_alpha_plane;
};

// Resolves derived values and precomputes constants. Does not judge feasibility.
Model make_model(const Design& design);

// Pair k (0..3) of leg i, and whether the leg is in plane pi1 (legs 1-4).
constexpr int pair_of_leg(int leg) { return leg / 2; }
constexpr int plane_of_leg(int leg) { return leg < 4 ? 0 : 1; }

}  // namespace pw
