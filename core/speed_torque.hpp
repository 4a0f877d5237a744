// pipewalker/core/speed_torque.hpp — a joint's torque as a function of u = v/s at one sample,
// the exact speed limit's form of (2.16) (private to the core).
//
// The scaling law (docs/MODEL.md#exact-v-the-scaling-law): q' = u dq/dtheta, q'' = u^2 d2q/dtheta2
// and D = u^2 D2, D2 = d2(sum of Mx)/dtheta2, so (2.16) of core/leg_dynamics.hpp with the
// reactions (4.10)-(4.22) of core/reactions.hpp becomes, per kappa rule:
//  - kappa 1/4: M(u) = A + B u^2 + C E(u), E(u) = sqrt(Phi^2 + (Q(u)/4)^2), Q(u) = Q0 + D2 u^2,
//    Q0 = P sin(delta): A = dPi/dq + arm_F Q0/4 + arm_N nu-term, B = inertial + arm_F D2/4,
//    C = arm_N / mu; a swinging leg has A = dPi/dq, B = inertial, C = 0;
//  - minmax: M(u) = inertial u^2 + dPi/dq + arm_F F + arm_N N with the reactions F, N at u.
// Inline: the solvers, the rest check and the margins' vectorised loops all evaluate these.
#pragma once

#include <algorithm>
#include <cmath>

namespace pw::detail {

constexpr double kQuarter = 0.25;  // kappa1 = kappa2 = 1/4 (4.10), (4.12)

// sqrt(a^2 + b^2) directly: the form the sample loops use (it overflows beyond about 1e154).
inline double hyp_direct(double a, double b) { return std::sqrt(a * a + b * b); }
// sqrt(a^2 + b^2) without overflow for any finite a, b: hyp_direct below 1e150, else scaled.
inline double hyp(double a, double b) {
  a = std::abs(a);
  b = std::abs(b);
  const double m = std::max(a, b);
  if (m < 1e150) return hyp_direct(a, b);
  const double x = a / m, y = b / m;
  return m * std::sqrt(x * x + y * y);
}

// E(u) = sqrt(phi^2 + (f0 + f1 u^2)^2): the kappa 1/4 reaction term of one side at one sample,
// f0 = Q0/4, f1 = D2/4.
struct Reaction {
  double phi = 0.0, f0 = 0.0, f1 = 0.0;
  double at(double u) const { return hyp(phi, f0 + f1 * (u * u)); }
};

// kappa 1/4: M(u) = A + B u^2 + C E(u) of one leg at one sample.
struct QuarterCoefficients {
  double A, B, C;
};
// gravity: dPi/dq of the leg; loaded: its pair stands; nu_term: its nu-term of (4.22).
inline QuarterCoefficients quarter_coefficients(double gravity, double inertial, double arm_F, double arm_N, bool loaded,
                                                double nu_term, double Q0, double D2, double mu) {
  if (!loaded) return {gravity, inertial, 0.0};
  return {gravity + arm_F * kQuarter * Q0 + arm_N * nu_term, inertial + arm_F * kQuarter * D2, arm_N / mu};
}
inline double quarter_torque(const QuarterCoefficients& c, double u, double E) { return c.A + c.B * u * u + c.C * E; }

// minmax (and any rule, given the reactions): M(u) = inertial u^2 + dPi/dq + arm_F F + arm_N N,
// drive_torque of core/leg_dynamics.hpp with the inertial term scaled by u^2 but the reactions'
// two terms summed first, as the exact pass always has: drive_torque's order of sums changes the
// margins of 877 of 1,500 random minmax designs in the last bits and one V_exact by 2e-13.
inline double swing_torque(double inertial, double gravity, double u) { return inertial * u * u + gravity; }
inline double loaded_torque(double inertial, double gravity, double arm_F, double arm_N, double u, double F, double N) {
  return swing_torque(inertial, gravity, u) + (arm_F * F + arm_N * N);
}

}  // namespace pw::detail
