// The Lagrange torques (2.16) against an independent computation: the Euler-Lagrange equations
// evaluated by finite differences of a kinetic and potential energy written directly from the
// link positions (not from (2.13)), with the foot force entering through the Jacobian.
#include "core/leg_dynamics.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace pw {
namespace {

const LegInertia kLegInertia{0.15, 0.19, 0.075, 0.01, 0.09, -0.02, 1.2, 0.8, 0.009, 0.011};
const std::array<double, 2> kGravity{-3.1, -8.7};

// Positions in the leg frame of link 1's centre, the knee, link 2's centre and the foot.
struct Points {
  double c1x, c1y, kx, ky, c2x, c2y, fx, fy;
};
Points points(double q1, double q2) {
  const LegInertia& L = kLegInertia;
  const double p = q1 - q2;
  Points P{};
  P.c1x = L.a1 * std::sin(q1) + L.b1 * std::cos(q1);
  P.c1y = -L.a1 * std::cos(q1) + L.b1 * std::sin(q1);
  P.kx = L.l1 * std::sin(q1);
  P.ky = -L.l1 * std::cos(q1);
  P.c2x = P.kx + L.a2 * std::sin(p) + L.b2 * std::cos(p);
  P.c2y = P.ky - L.a2 * std::cos(p) + L.b2 * std::sin(p);
  P.fx = P.kx + L.l2 * std::sin(p);
  P.fy = P.ky - L.l2 * std::cos(p);
  return P;
}

// Kinetic energy from first principles: link 1 rotates about the hip (I1 about the hip axis);
// link 2: knee velocity, rotation rate p', I2 about the knee axis.
double kinetic(double q1, double q2, double w1, double w2) {
  const LegInertia& L = kLegInertia;
  const double p = q1 - q2, wp = w1 - w2;
  const double vkx = L.l1 * std::cos(q1) * w1, vky = L.l1 * std::sin(q1) * w1;
  // r = knee -> centre of link 2; its velocity wp x r.
  const double rx = L.a2 * std::sin(p) + L.b2 * std::cos(p), ry = -L.a2 * std::cos(p) + L.b2 * std::sin(p);
  const double wrx = -wp * ry, wry = wp * rx;
  return 0.5 * L.I1 * w1 * w1 + 0.5 * L.m2 * (vkx * vkx + vky * vky) + L.m2 * (vkx * wrx + vky * wry) +
         0.5 * L.I2 * wp * wp;
}
double potential(double q1, double q2) {
  const Points P = points(q1, q2);
  return -(kLegInertia.m1 * (kGravity[0] * P.c1x + kGravity[1] * P.c1y) +
           kLegInertia.m2 * (kGravity[0] * P.c2x + kGravity[1] * P.c2y));
}

TEST(LegDynamics, TorquesEqualEulerLagrangeByFiniteDifferences) {
  const double h = 1e-5;
  for (double q1 : {-0.7, 0.2, 0.9})
    for (double q2 : {-1.1, 0.4, 1.2})
      for (double w1 : {-0.8, 0.5})
        for (double w2 : {-0.3, 1.1}) {
          const double a1 = 2.3, a2 = -1.7, F = 13.0, N = 41.0;
          // Trajectory q(t) = q + w t + a t^2 / 2.
          auto q_at = [&](double t, int j) { return (j == 0 ? q1 + w1 * t + 0.5 * a1 * t * t : q2 + w2 * t + 0.5 * a2 * t * t); };
          auto w_at = [&](double t, int j) { return j == 0 ? w1 + a1 * t : w2 + a2 * t; };
          auto dK_dw = [&](double t, int j) {
            const double Q1 = q_at(t, 0), Q2 = q_at(t, 1), W1 = w_at(t, 0), W2 = w_at(t, 1);
            return j == 0 ? (kinetic(Q1, Q2, W1 + h, W2) - kinetic(Q1, Q2, W1 - h, W2)) / (2 * h)
                          : (kinetic(Q1, Q2, W1, W2 + h) - kinetic(Q1, Q2, W1, W2 - h)) / (2 * h);
          };
          std::array<double, 2> M_ref{};
          for (int j = 0; j < 2; ++j) {
            const double ddt = (dK_dw(h, j) - dK_dw(-h, j)) / (2 * h);
            const double dq1 = j == 0 ? h : 0, dq2 = j == 1 ? h : 0;
            const double dK_dq = (kinetic(q1 + dq1, q2 + dq2, w1, w2) - kinetic(q1 - dq1, q2 - dq2, w1, w2)) / (2 * h);
            const double dPi = (potential(q1 + dq1, q2 + dq2) - potential(q1 - dq1, q2 - dq2)) / (2 * h);
            const Points Pp = points(q1 + dq1, q2 + dq2), Pm = points(q1 - dq1, q2 - dq2);
            const double Qforce = F * (Pp.fx - Pm.fx) / (2 * h) + N * (Pp.fy - Pm.fy) / (2 * h);  // (2.15)
            M_ref[j] = ddt - dK_dq + dPi - Qforce;
          }
          const FootXY unused{};
          (void)unused;
          JointTrig t{std::sin(q1), std::cos(q1), std::sin(q2), std::cos(q2), std::sin(q1 - q2), std::cos(q1 - q2)};
          const TorqueTerms terms = torque_terms(kLegInertia, t, {w1, w2, a1, a2}, kGravity);
          const auto M = drive_torques(terms, F, N);
          EXPECT_NEAR(M[0], M_ref[0], 2e-5) << q1 << " " << q2;
          EXPECT_NEAR(M[1], M_ref[1], 2e-5) << q1 << " " << q2;
        }
}

TEST(LegDynamics, MassMomentAndItsSecondDerivative) {
  const double q1 = 0.4, q2 = 0.9, w1 = 0.7, w2 = -0.5, a1 = 1.3, a2 = 0.6, h = 1e-4;
  auto Mx = [&](double t) {
    const double Q1 = q1 + w1 * t + 0.5 * a1 * t * t, Q2 = q2 + w2 * t + 0.5 * a2 * t * t;
    const Points P = points(Q1, Q2);
    return kLegInertia.m1 * P.c1x + kLegInertia.m2 * P.c2x;  // (2.5) times (m1 + m2)
  };
  JointTrig t{std::sin(q1), std::cos(q1), std::sin(q2), std::cos(q2), std::sin(q1 - q2), std::cos(q1 - q2)};
  EXPECT_NEAR(leg_mass_moment(kLegInertia, t).Mx, Mx(0), 1e-14);
  EXPECT_NEAR(leg_mass_moment_x_dd(kLegInertia, t, {w1, w2, a1, a2}), (Mx(h) - 2 * Mx(0) + Mx(-h)) / (h * h), 1e-6);
}

}  // namespace
}  // namespace pw
