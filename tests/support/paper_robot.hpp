// Test helpers: pieces of the paper's robot the core tests share: its hip drive's limits and the
// robot with a given link 2 and gait (step length s, x2 of every pair).
#pragma once

#include "core/design.hpp"
#include "core/drive_limits.hpp"

namespace pw_test {

// The paper's hip drive, as the default Design has it: w0 [rad/s], M_*, M^*, M0 [N m].
inline const pw::DriveLimits kHip{1.363, 43.0, 68.0, 276.0};

inline pw::Design with_gait(double l2, double s, double x2) {
  pw::Design d;
  d.l2 = l2;
  d.s = s;
  d.x2 = {x2, x2, x2, x2};
  return d;
}

}  // namespace pw_test
