// pipewalker/core/kinematics.hpp — one two-link leg in its leg frame A_i x_i y_i (section 1).
//
// Forward kinematics (1.4), inverse kinematics (1.5) on either knee branch gamma = +-1, the
// reach condition (1.6), and joint rates from foot rates through the Jacobian of (1.4). The
// per-sample formulas are inline here, the one place they are written: the time-domain step and
// the exact speed limit's vectorised kinematic pass (core/kinematic_pass.cpp) both call them.
// Angles: q1 at the hip, q2 the knee's relative angle; p = q1 - q2 is link 2's absolute angle.
#pragma once

#include <cmath>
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

// (1.5) for one foot position: the trig of the configuration reaching (x, y) on branch g = +-1.0,
// and whether (1.6) holds, |l1 - l2| <= sqrt(x^2 + y^2) <= l1 + l2 (r^2 > 0 and A^2 >= 0 within
// round-off; a borderline A^2 is taken as 0, the fully stretched or folded leg). Out of reach the
// trig is meaningless. Inline: the exact speed limit's sample loops vectorise it.
struct ReachedTrig {
  JointTrig trig;
  bool reached;
  double r2, A2;  // x^2 + y^2 [m^2], A^2 of (1.5) before clamping [m^4]
};
inline ReachedTrig inverse_kinematics_trig(const LegLengths& leg, double x, double y, double g) {
  const double l1 = leg.l1, l2 = leg.l2;
  const double r2 = x * x + y * y;
  // (1.5)
  const double A2 = 2.0 * (l1 * l1 + l2 * l2) * r2 - r2 * r2 - (l1 * l1 - l2 * l2) * (l1 * l1 - l2 * l2);
  const double scale = (l1 + l2) * (l1 + l2) * (l1 + l2) * (l1 + l2);
  const bool reached = !(r2 <= 0.0) & !(A2 < -1e-12 * scale);  // (no branch: the loops vectorise)
  const double A = std::sqrt(A2 < 0.0 ? 0.0 : A2);
  const double k = r2 + l1 * l1 - l2 * l2;
  JointTrig t;
  t.s1 = (x * k - g * y * A) / (2.0 * l1 * r2);
  t.c1 = -(y * k + g * x * A) / (2.0 * l1 * r2);
  t.s2 = g * A / (2.0 * l1 * l2);
  t.c2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
  // p = q1 - q2
  t.sp = t.s1 * t.c2 - t.c1 * t.s2;
  t.cp = t.c1 * t.c2 + t.s1 * t.s2;
  return {t, reached, r2, A2};
}

// (1.5): trig of the configuration reaching (x, y) on branch gamma (+1 or -1); nullopt when
// (1.6) fails (inverse_kinematics_trig).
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
inline JointRates joint_rates(const LegLengths& leg, const JointTrig& t, double dx, double dy, double ddx,
                              double ddy) {
  const double l1 = leg.l1, l2 = leg.l2;
  // Jacobian of (1.4) in (q1, q2): columns d/dq1, d/dq2.
  const double j11 = l1 * t.c1 + l2 * t.cp, j12 = -l2 * t.cp;
  const double j21 = l1 * t.s1 + l2 * t.sp, j22 = -l2 * t.sp;
  const double det = l1 * l2 * t.s2;  // = j11 j22 - j12 j21
  JointRates r;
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
