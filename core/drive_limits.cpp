#include "core/drive_limits.hpp"

#include <algorithm>
#include <cmath>

namespace pw {

double envelope_psi(const DriveLimits& dl, double w) {
  // (5.6)
  if (w < 0.0) return dl.braking_torque;
  return std::min(dl.current_torque, dl.stall_torque * (1.0 - w / dl.max_speed));
}

EnvelopeSlack envelope_slack(const DriveLimits& dl, double qd, double M) {
  EnvelopeSlack s{};
  s.speed = dl.max_speed - std::abs(qd);  // (5.5)
  // Upper bound Psi(q'), lower bound -Psi(-q'); name the piece that applies.
  auto piece = [&](double w, double& bound) {
    if (w < 0.0) {
      bound = dl.braking_torque;
      return LimitCondition::BrakingLimit;
    }
    const double line = dl.stall_torque * (1.0 - w / dl.max_speed);
    if (line < dl.current_torque) {
      bound = line;
      return LimitCondition::MotorLine;
    }
    bound = dl.current_torque;
    return LimitCondition::CurrentLimit;
  };
  double up = 0.0, lo = 0.0;
  const LimitCondition cu = piece(qd, up);
  const LimitCondition cl = piece(-qd, lo);
  const double su = up - M, sl = M + lo;
  if (su <= sl) {
    s.torque = su;
    s.torque_condition = cu;
  } else {
    s.torque = sl;
    s.torque_condition = cl;
  }
  return s;
}

}  // namespace pw
