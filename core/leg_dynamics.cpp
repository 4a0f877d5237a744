#include "core/leg_dynamics.hpp"

namespace pw {

TorqueTerms torque_terms(const LegInertia& L, const JointTrig& t, const JointRates& r,
                         const std::array<double, 2>& g_leg) {
  TorqueTerms out = motion_terms(L, t, r);
  out.gravity = gravity_torque(leg_mass_moment(L, t), g_leg);
  return out;
}

}  // namespace pw
