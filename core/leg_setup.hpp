// pipewalker/core/leg_setup.hpp — small helpers shared by the step simulation and the exact
// speed limit: a Model's leg lengths, inertia and drive limits in the shapes the physics takes.
#pragma once

#include "core/drive_limits.hpp"
#include "core/kinematics.hpp"
#include "core/leg_dynamics.hpp"
#include "core/model.hpp"

namespace pw {

inline LegLengths leg_lengths(const Model& mo) { return {mo.design.l1, mo.design.l2}; }

inline LegInertia leg_inertia(const Model& mo) {
  const Design& d = mo.design;
  return {d.l1, d.l2, d.a1, d.b1, mo.a2, mo.b2, d.m1, d.m2, d.I1, mo.I2};
}

inline const DriveLimits& drive_of(const Model& mo, int joint) {
  return joint == 0 ? mo.design.hip : mo.design.knee;
}

// The supporting plane at step phase theta: legs 1-4 on [0, 1/2), legs 5-8 on [1/2, 1).
// Front and rear pair of each plane: (1,2), (3,4) and (5,6), (7,8).
inline int front_pair(int plane) { return plane == 0 ? 0 : 2; }
inline int rear_pair(int plane) { return plane == 0 ? 1 : 3; }

}  // namespace pw
