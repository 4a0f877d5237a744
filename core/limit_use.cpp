#include "core/limit_use.hpp"

#include <cmath>

namespace pw {

LimitUse limit_use(const DriveLimits& dl, double qdot, double M) {
  const double speed_use = std::abs(qdot) / dl.max_speed;  // (5.5)
  const double w = M >= 0.0 ? qdot : -qdot;                 // (5.6): the bound M presses against
  const double m = std::abs(M);
  const LimitCondition torque_condition = envelope_piece(dl, w);
  double torque_use;
  switch (torque_condition) {
    case LimitCondition::BrakingLimit: torque_use = m / dl.braking_torque; break;
    case LimitCondition::MotorLine: torque_use = m / dl.stall_torque + w / dl.max_speed; break;
    default: torque_use = m / dl.current_torque; break;
  }
  if (speed_use > torque_use) return {speed_use, LimitCondition::SpeedLimit};
  return {torque_use, torque_condition};
}

const DriveLimits& joint_drive(const Design& design, int joint) { return joint == 0 ? design.hip : design.knee; }

std::vector<std::array<double, 2>> envelope_polygon(const DriveLimits& dl) {
  const double w0 = dl.max_speed, ws = envelope_corner(dl);
  const double Mb = dl.braking_torque, Mc = dl.current_torque;
  return {{-w0, Mb}, {0, Mb}, {0, Mc}, {ws, Mc}, {w0, 0.0},        // upper: Psi(q')
          {w0, -Mb}, {0, -Mb}, {0, -Mc}, {-ws, -Mc}, {-w0, 0.0},   // lower: -Psi(-q')
          {-w0, Mb}};
}

ClosestLimit closest_limit(const Model& model, const StepTrajectory& step, int leg, int joint) {
  ClosestLimit best;
  best.at.use = -1.0;
  const bool one = leg >= 0 && leg < kLegs && (joint == 0 || joint == 1);
  for (int n = 0; n < step.n_samples; ++n)
    for (int i = one ? leg : 0; i < (one ? leg + 1 : kLegs); ++i)
      for (int j = one ? joint : 0; j < (one ? joint + 1 : 2); ++j) {
        const std::size_t k = StepTrajectory::at(n, i, j);
        const LimitUse u = limit_use(joint_drive(model.design, j), step.qdot[k], step.torque[k]);
        if (u.use > best.at.use) best = {n, i, j, u};
      }
  return best;
}

}  // namespace pw
