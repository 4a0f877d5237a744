// pipewalker/core/drive_limits.hpp — the drive envelope (5.5)-(5.6), Fig. 4 of the paper.
//
//   |q'| <= w0                               (5.5)  speed limit
//   -Psi(-q') <= M <= Psi(q')                (5.6)
//   Psi(w) = Mb               for -w0 <= w < 0        braking limit
//          = Mc               for 0 <= w <= w* = w0 (1 - Mc/M0)   current limit
//          = M0 (1 - w/w0)    for w* < w <= w0        DC motor line
//
// The one place the envelope is written, in the forms its users need: Psi and the piece that
// applies at one point (envelope_psi, envelope_piece), the slacks (speed_slack, torque_slack,
// envelope_slack: the step's check, the margins, the rest check), and along u = v/s for the exact
// speed limit, where q' = u dq/dtheta: the pieces as bounds affine in u (envelope_pieces) and a
// floor of Psi over [0, U] (EnvelopeFloor, the screens). The point forms are inline and free of
// branches the compiler cannot if-convert, so the exact pass's sample loops vectorise them.
#pragma once

#include <cmath>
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

// (5.6): Psi(w) for |w| <= w0 [N m]. The motor line applies where it is below Mc (a NaN w gives Mc).
inline double envelope_psi(const DriveLimits& dl, double w) {
  const double line = dl.stall_torque * (1.0 - w / dl.max_speed);
  const double driving = line < dl.current_torque ? line : dl.current_torque;
  return w < 0.0 ? dl.braking_torque : driving;
}
// w* = w0 (1 - Mc/M0): where the motor line meets the current limit (Fig. 4's corner).
inline double envelope_corner(const DriveLimits& dl) {
  return dl.max_speed * (1.0 - dl.current_torque / dl.stall_torque);
}
// The piece of Psi that applies at w (as envelope_psi decides it).
inline LimitCondition envelope_piece(const DriveLimits& dl, double w) {
  if (w < 0.0) return LimitCondition::BrakingLimit;
  return dl.stall_torque * (1.0 - w / dl.max_speed) < dl.current_torque ? LimitCondition::MotorLine
                                                                          : LimitCondition::CurrentLimit;
}

// (5.5): w0 - |q'| [rad/s].
inline double speed_slack(const DriveLimits& dl, double qdot) { return dl.max_speed - std::abs(qdot); }
// (5.6): min(Psi(q') - M, M + Psi(-q')) [N m]; negative: violated.
inline double torque_slack(const DriveLimits& dl, double qdot, double M) {
  const double su = envelope_psi(dl, qdot) - M, sl = M + envelope_psi(dl, -qdot);
  return su <= sl ? su : sl;
}

// Slack of the envelope at (q', M): the smallest of the slacks of the conditions that apply,
// and which one it is. Speed slack in rad/s, torque slacks in N m; negative means violated.
struct EnvelopeSlack {
  double speed;   // w0 - |q'|  [rad/s]
  double torque;  // min(Psi(q') - M, M + Psi(-q'))  [N m]
  LimitCondition torque_condition;
  bool ok() const { return speed >= 0.0 && torque >= 0.0; }
};
inline EnvelopeSlack envelope_slack(const DriveLimits& dl, double qdot, double M) {
  const double su = envelope_psi(dl, qdot) - M, sl = M + envelope_psi(dl, -qdot);
  return {speed_slack(dl, qdot), su <= sl ? su : sl, su <= sl ? envelope_piece(dl, qdot) : envelope_piece(dl, -qdot)};
}

// ---- along u = v/s: q' = u dq, dq = dq/dtheta ---------------------------------------------

// The motor line's slope in u: M0 |dq| / w0 [N m per unit u] (the conditions' form).
inline double motor_slope(const DriveLimits& dl, double dq) { return dl.stall_torque * std::abs(dq) / dl.max_speed; }
// The motor line's slope per unit |q'|, M0 / w0 [N m s]: times a bound on |q'| (or on u |dq|) the
// line's drop there, the form the screens' floor and the lower bounds on roots take.
inline double motor_rate(const DriveLimits& dl) { return dl.stall_torque / dl.max_speed; }

// Each piece of Psi(+-u dq) is affine in u, b0 - b1 u: for w = u dq > 0 the current limit and the
// motor line (Psi is their minimum), for w < 0 the braking limit, for dq = 0 the current limit.
// Upper bounds M <= b0 - b1 u come from Psi(u dq), lower bounds M >= -(b0 - b1 u) from Psi(-u dq).
// line_slope: the motor line's b1, motor_slope(dl, dq) (or motor_rate(dl) |dq| for bounds).
struct EnvelopePiece {
  double b0, b1;  // [N m], [N m per unit u]
  LimitCondition kind;
};
struct EnvelopePieces {
  EnvelopePiece upper[2], lower[2];
  int n_upper = 0, n_lower = 0;
};
inline EnvelopePieces envelope_pieces(const DriveLimits& dl, double dq, double line_slope) {
  const EnvelopePiece current{dl.current_torque, 0.0, LimitCondition::CurrentLimit};
  const EnvelopePiece line{dl.stall_torque, line_slope, LimitCondition::MotorLine};
  const EnvelopePiece braking{dl.braking_torque, 0.0, LimitCondition::BrakingLimit};
  EnvelopePieces p;
  if (dq > 0.0) {
    p.upper[p.n_upper++] = current;
    p.upper[p.n_upper++] = line;
    p.lower[p.n_lower++] = braking;
  } else if (dq < 0.0) {
    p.upper[p.n_upper++] = braking;
    p.lower[p.n_lower++] = current;
    p.lower[p.n_lower++] = line;
  } else {
    p.upper[p.n_upper++] = current;
    p.lower[p.n_lower++] = current;
  }
  return p;
}

// A floor of Psi(w) and Psi(-w) over all |w| <= U |dq|: min(M0 - slope |dq|, Mc, Mb) with the
// motor line's slope at U, slope = M0 U / w0, taken once per joint (the screens' bound).
struct EnvelopeFloor {
  double M0, slope, Mcb;  // stall torque, M0 U / w0, min(Mc, Mb)
  double at(double dq) const {
    const double line = M0 - slope * std::abs(dq);
    return Mcb < line ? Mcb : line;
  }
};
inline EnvelopeFloor envelope_floor(const DriveLimits& dl, double U) {
  return {dl.stall_torque, motor_rate(dl) * U,
          dl.braking_torque < dl.current_torque ? dl.braking_torque : dl.current_torque};
}

}  // namespace pw
