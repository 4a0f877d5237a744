// A random design with every parameter varied, feasible under the gait constraints (tests only).
#pragma once

#include <cmath>
#include <random>

#include "core/gait.hpp"
#include "core/speed_limit.hpp"

namespace pw::testing {

inline Design random_design(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * U(rng); };
  for (;;) {
    Design d;
    d.l1 = in(0.11, 0.19);
    d.l2 = in(0.11, 0.25);
    d.a = in(0.3, 0.5);
    d.b = -in(0.3, 0.5);
    d.a1 = in(0.3, 0.7) * d.l1;
    d.b1 = in(-0.02, 0.02);
    d.a2 = in(0.3, 0.7) * d.l2;
    d.b2 = in(-0.02, 0.02);
    d.m = in(3, 8);
    d.m1 = in(0.5, 1.5);
    d.m2 = in(0.5, 1.5);
    d.I1 = in(0.5, 1.5) * d.m1 * d.l1 * d.l1 / 3;
    d.I2 = in(0.5, 1.5) * d.m2 * d.l2 * d.l2 / 3;
    d.roll = in(-M_PI / 2, M_PI / 2);
    d.inclination = in(-M_PI / 2, M_PI / 2);
    d.mu = in(0.6, 1.5);
    d.tau_ratio = in(0.0, 0.1);
    for (auto* dl : {&d.hip, &d.knee}) {
      dl->max_speed *= in(0.7, 1.5);
      dl->current_torque *= in(1.0, 1.8);
      dl->braking_torque = dl->current_torque * in(1.1, 2.0);
      dl->stall_torque *= in(0.8, 1.5);
    }
    for (auto& g : d.gamma) g = U(rng) < 0.8 ? 1 : -1;
    d.solver.kappa = U(rng) < 0.25 ? KappaRule::MinMax : KappaRule::Quarter;
    Model m = make_model(d);
    const GaitBounds b = gait_bounds(m);
    if (!(b.s_max > 0.02)) continue;
    d.s = in(0.01, b.s_max);
    m = make_model(d);
    const GaitBounds b2 = gait_bounds(m);
    if (!(b2.x2_max > b2.x2_min)) continue;
    for (auto& x : d.x2) x = in(b2.x2_min, b2.x2_max);
    m = make_model(d);
    if (!check_gait(m).feasible) continue;
    SpeedWorkspace ws;
    if (!kinematic_pass(m, ws)) continue;
    return d;
  }
}

}  // namespace pw::testing
