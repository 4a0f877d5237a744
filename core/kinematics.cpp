#include "core/kinematics.hpp"

#include <cmath>

namespace pw {

FootXY forward_kinematics(const LegLengths& leg, double q1, double q2) {
  // (1.4)
  return {leg.l1 * std::sin(q1) + leg.l2 * std::sin(q1 - q2),
          -leg.l1 * std::cos(q1) - leg.l2 * std::cos(q1 - q2)};
}

bool reachable(const LegLengths& leg, double x, double y) {
  const double r = std::sqrt(x * x + y * y);
  const double tol = 1e-12 * (leg.l1 + leg.l2);
  return r >= std::abs(leg.l1 - leg.l2) - tol && r <= leg.l1 + leg.l2 + tol;  // (1.6)
}

std::optional<JointTrig> inverse_kinematics(const LegLengths& leg, double x, double y, int gamma) {
  const double l1 = leg.l1, l2 = leg.l2;
  const double r2 = x * x + y * y;
  if (r2 <= 0.0) return std::nullopt;
  // (1.5)
  double A2 = 2.0 * (l1 * l1 + l2 * l2) * r2 - r2 * r2 - (l1 * l1 - l2 * l2) * (l1 * l1 - l2 * l2);
  const double scale = (l1 + l2) * (l1 + l2) * (l1 + l2) * (l1 + l2);
  if (A2 < 0.0) {
    if (A2 < -1e-12 * scale) return std::nullopt;
    A2 = 0.0;
  }
  const double A = std::sqrt(A2);
  const double g = gamma >= 0 ? 1.0 : -1.0;
  const double k = r2 + l1 * l1 - l2 * l2;
  JointTrig t{};
  t.s1 = (x * k - g * y * A) / (2.0 * l1 * r2);
  t.c1 = -(y * k + g * x * A) / (2.0 * l1 * r2);
  t.s2 = g * A / (2.0 * l1 * l2);
  t.c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  // p = q1 - q2
  t.sp = t.s1 * t.c2 - t.c1 * t.s2;
  t.cp = t.c1 * t.c2 + t.s1 * t.s2;
  return t;
}

void angles_of(const JointTrig& t, double& q1, double& q2) {
  q1 = std::atan2(t.s1, t.c1);
  q2 = std::atan2(t.s2, t.c2);
}

JointRates joint_rates(const LegLengths& leg, const JointTrig& t, double dx, double dy, double ddx,
                       double ddy) {
  const double l1 = leg.l1, l2 = leg.l2;
  // Jacobian of (1.4) in (q1, q2): columns d/dq1, d/dq2.
  const double j11 = l1 * t.c1 + l2 * t.cp, j12 = -l2 * t.cp;
  const double j21 = l1 * t.s1 + l2 * t.sp, j22 = -l2 * t.sp;
  const double det = l1 * l2 * t.s2;  // = j11 j22 - j12 j21
  JointRates r{};
  r.dq1 = (j22 * dx - j12 * dy) / det;
  r.dq2 = (-j21 * dx + j11 * dy) / det;
  // Second derivatives: J ddq = ddp - (velocity-product terms of d2(1.4)).
  const double dp = r.dq1 - r.dq2;
  const double hx = -l1 * t.s1 * r.dq1 * r.dq1 - l2 * t.sp * dp * dp;
  const double hy = l1 * t.c1 * r.dq1 * r.dq1 + l2 * t.cp * dp * dp;
  const double bx = ddx - hx, by = ddy - hy;
  r.ddq1 = (j22 * bx - j12 * by) / det;
  r.ddq2 = (-j21 * bx + j11 * by) / det;
  return r;
}

}  // namespace pw
