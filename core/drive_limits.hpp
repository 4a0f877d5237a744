// pipewalker/core/drive_limits.hpp — the drive envelope (5.5)-(5.6), Fig. 4 of the paper.
//
//   |q'| <= w0                               (5.5)  speed limit
//   -Psi(-q') <= M <= Psi(q')                (5.6)
//   Psi(w) = Mb               for -w0 <= w < 0        braking limit
//          = Mc               for 0 <= w <= w* = w0 (1 - Mc/M0)   current limit
//          = M0 (1 - w/w0)    for w* < w <= w0        DC motor line
#pragma once

#include <string_view>

#include "core/design.hpp"

namespace pw {

enum class LimitCondition {
  None = 0,
  SpeedLimit,    // (5.5)
  CurrentLimit,  // Mc piece of (5.6)
  MotorLine,     // M0 (1 - |q'|/w0) piece of (5.6)
  BrakingLimit,  // Mb piece of (5.6)
};
PW_ENUM_WORDS(LimitCondition, "none", "speed_limit", "current_limit", "motor_line", "braking_limit");

// The joints' words, by joint index (0: hip, q1; 1: knee, q2): the one place they are spelt.
inline constexpr std::string_view kJointNames[] = {"hip", "knee"};
constexpr std::string_view joint_name(int joint) { return joint == 0 ? kJointNames[0] : kJointNames[1]; }

// Psi of (5.6) for |w| <= w0.
double envelope_psi(const DriveLimits& drive, double w);

// Slack of the envelope at (q', M): the smallest of the slacks of the conditions that apply,
// and which one it is. Speed slack in rad/s, torque slacks in N m; negative means violated.
struct EnvelopeSlack {
  double speed;   // w0 - |q'|  [rad/s]
  double torque;  // min(Psi(q') - M, M + Psi(-q'))  [N m]
  LimitCondition torque_condition;
  bool ok() const { return speed >= 0.0 && torque >= 0.0; }
};
EnvelopeSlack envelope_slack(const DriveLimits& drive, double qdot, double M);

}  // namespace pw
