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
  const ReachedTrig ik = inverse_kinematics_trig(leg, x, y, gamma >= 0 ? 1.0 : -1.0);
  if (!ik.reached) return std::nullopt;
  return ik.trig;
}

void angles_of(const JointTrig& t, double& q1, double& q2) {
  q1 = std::atan2(t.s1, t.c1);
  q2 = std::atan2(t.s2, t.c2);
}

}  // namespace pw
