// pipewalker/core/limit_use.hpp — how much of its drive envelope (5.5)-(5.6) a joint uses.
//
// For plots and reports: a point (q', M) uses the fraction `use` of the envelope, 1 on its
// boundary, above 1 outside. Per piece: |q'|/w0 for the speed limit (5.5); for (5.6), with
// w = q' when M >= 0 and w = -q' when M < 0 (the argument of Psi the torque presses against),
// |M|/Mb while braking (w < 0), |M|/Mc up to w* = w0 (1 - Mc/M0), |M|/M0 + w/w0 on the motor
// line, the piece as drive_limits.hpp's envelope_piece decides it. V itself never uses this: the
// speed limit works with the slacks of drive_limits.hpp.
#pragma once

#include <array>
#include <vector>

#include "core/design.hpp"
#include "core/drive_limits.hpp"
#include "core/step.hpp"

namespace pw {

struct LimitUse {
  double use = 0.0;                                 // 1 on the envelope's boundary
  LimitCondition condition = LimitCondition::None;  // the piece nearest
};
LimitUse limit_use(const DriveLimits& drive, double qdot, double M);

// The drive of joint 0 (hip) or 1 (knee).
const DriveLimits& joint_drive(const Design& design, int joint);

// The admissible (q', M) region of (5.5)-(5.6) as a closed polygon, counter-clockwise from
// (-w0, Mb): upper boundary Psi(q'), then the lower one -Psi(-q') [rad/s, N m].
std::vector<std::array<double, 2>> envelope_polygon(const DriveLimits& drive);

// The sample, leg and joint of a step closest to (or furthest beyond) its envelope: the
// largest use. With leg >= 0 and joint >= 0 given, only that joint's samples are searched.
struct ClosestLimit {
  int sample = -1, leg = -1, joint = -1;
  LimitUse at;
};
ClosestLimit closest_limit(const Model& model, const StepTrajectory& step, int leg = -1, int joint = -1);

}  // namespace pw
