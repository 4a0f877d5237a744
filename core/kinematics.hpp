// pipewalker/core/kinematics.hpp — one two-link leg in its leg frame A_i x_i y_i (section 1).
//
// Forward kinematics (1.4), inverse kinematics (1.5) on either knee branch gamma = +-1, the
// reach condition (1.6), and joint rates from foot rates through the Jacobian of (1.4).
// Angles: q1 at the hip, q2 the knee's relative angle; p = q1 - q2 is link 2's absolute angle.
#pragma once

#include <optional>

namespace pw {

struct LegLengths {
  double l1, l2;  // [m]
};

// Sines and cosines of a leg configuration; the physics needs nothing else.
struct JointTrig {
  double s1, c1;  // sin q1, cos q1
  double s2, c2;  // sin q2, cos q2
  double sp, cp;  // sin p, cos p with p = q1 - q2
};

struct FootXY {
  double x, y;  // [m], leg frame
};

// (1.4): foot position of angles (q1, q2).
FootXY forward_kinematics(const LegLengths& leg, double q1, double q2);

// (1.5): trig of the configuration reaching (x, y) on branch gamma (+1 or -1); nullopt when
// (1.6) fails, |l1 - l2| <= sqrt(x^2 + y^2) <= l1 + l2. A borderline A^2 within round-off of 0
// is taken as 0 (the fully stretched or folded leg).
std::optional<JointTrig> inverse_kinematics(const LegLengths& leg, double x, double y, int gamma);

// Whether (x, y) satisfies (1.6).
bool reachable(const LegLengths& leg, double x, double y);

// Angles from trig: q1 = atan2(s1, c1), q2 = atan2(s2, c2) [rad].
void angles_of(const JointTrig& trig, double& q1, double& q2);

// Joint rates from foot rates by differentiating (1.4):  J dq = dp,  J ddq = ddp - (dJ) dq.
// Works for any one parameter (time or phase). det J = l1 l2 sin q2; a stretched knee
// (sin q2 = 0) makes rates infinite, reported as non-finite values.
struct JointRates {
  double dq1, dq2;    // first derivatives
  double ddq1, ddq2;  // second derivatives
};
JointRates joint_rates(const LegLengths& leg, const JointTrig& trig, double dx, double dy,
                       double ddx, double ddy);

}  // namespace pw
