// pipewalker/core/gait.hpp — the alternating periodic symmetric gait of section 3.
//
// The foot law (3.6), (3.10), (3.11) as a function of the phase theta = t/T in [0, 1) of the
// leg's own cycle (support on [0, 1/2), swing on [1/2, 1)), with analytic first and second
// derivatives in theta. With tau = tau1 T fixed the law depends on theta alone
// (docs/MODEL.md#exact-v-the-scaling-law): time derivatives follow as d/dt = (1/T) d/dtheta.
// A time-domain form written straight from (3.10) serves as an independent check (and as the
// paper's scan).
// The gait constraints (3.12), (3.14), (3.17), (5.7), (5.8) decide feasibility.
#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include "core/model.hpp"

namespace pw {

// Foot of one leg in its leg frame [m], with derivatives in the phase theta (or in time).
struct FootState {
  double x, y;        // position (x_i, y_i)
  double dx, dy;      // d/dtheta [m] (or d/dt [m/s] for the time-domain form)
  double ddx, ddy;    // d2/dtheta2 [m] (or d2/dt2 [m/s^2])
  bool supporting;    // in the support phase [0, 1/2): carries load
};

// Leg's own phase for pair k at step phase theta in [0, 1]: pairs (5,6), (7,8) run the law
// shifted by half a period. Reduced into [0, 1), so theta = 1 is theta = 0 (periodicity, 3.5).
inline double leg_phase(int pair, double theta) {
  double p = pair >= 2 ? theta + 0.5 : theta;
  while (p >= 1.0) p -= 1.0;
  return p;
}

// The constants of one foot law in phase (touchdown x2), from (3.6), (3.9), (3.10), (3.11).
struct FootLaw {
  double x2, x1, s, tau;  // touchdown, lift-off x2 - s/2, step [m]; tau1
  double W;               // w T^2 = s / (1/4 - tau1)^2 (3.9) [m]
  double om, half, h;     // pi / (1/4 - tau1), Delta / 2 [m], clearance h [m]
};
inline FootLaw foot_law_of(const Model& mo, double x2) {
  const double s = mo.design.s, tau = mo.tau1;
  const double quarter = 0.25 - tau;  // T/4 - tau, in periods
  return {x2, x2 - 0.5 * s, s, tau, s / (quarter * quarter), std::numbers::pi / quarter, 0.5 * mo.lift, mo.h};
}

// The foot law in phase (3.6), (3.10), (3.11) at the leg's phase ph in [0, 1): the one place it is
// written (foot_law_at and the exact speed limit's kinematic pass call it).
inline FootState foot_law(const FootLaw& c, double ph) {
  FootState f{};
  f.y = -c.h;
  if (ph < 0.5) {  // support (3.6)
    f.x = c.x2 - c.s * ph;
    f.dx = -c.s;
    f.supporting = true;
    return f;
  }
  // Swing (3.10)
  if (ph <= 0.5 + c.tau) {
    f.x = c.x1 - c.s * (ph - 0.5);
    f.dx = -c.s;
  } else if (ph <= 0.75) {
    const double r = ph - 0.5 - c.tau;
    f.x = c.x1 - c.s * (ph - 0.5) + 0.5 * c.W * r * r;
    f.dx = -c.s + c.W * r;
    f.ddx = c.W;
  } else if (ph <= 1.0 - c.tau) {
    const double r = ph - 1.0 + c.tau;
    f.x = c.x1 - c.s * (ph - 1.5) - 0.5 * c.W * r * r;
    f.dx = -c.s - c.W * r;
    f.ddx = -c.W;
  } else {
    f.x = c.x1 - c.s * (ph - 1.5);
    f.dx = -c.s;
  }
  // (3.11): lift on [1/2 + tau, 1 - tau]
  if (ph >= 0.5 + c.tau && ph <= 1.0 - c.tau) {
    const double arg = c.om * (ph - 0.5 - c.tau);
    const double cs = std::cos(arg), sn = std::sin(arg);
    f.y = -c.h + c.half * (1.0 - cs);
    f.dy = c.half * c.om * sn;
    f.ddy = c.half * c.om * c.om * cs;
  }
  return f;
}

// Foot law in phase for pair k (touchdown x2 of that pair), (3.6), (3.10), (3.11).
FootState foot_law_phase(const Model& model, int pair, double phase);
// The same for a given touchdown position x2 [m].
FootState foot_law_at(const Model& model, double x2, double phase);

// Foot law in time at speed v [m/s], time t in [0, T), T = s / v, written from (3.6), (3.10),
// (3.11) with w = s (T/4 - tau)^-2 (3.9). Derivatives in time.
FootState foot_law_time(const Model& model, int pair, double t, double v);

// Gait feasibility: the constraints that make the tables' "-" cells.
struct GaitCheck {
  bool feasible = true;
  std::string condition;  // empty when feasible, e.g. "(5.7) x2 of pair (1,2) = 0.14 m above 0.1289 m"
};
// explain = false: the same tests, faster, with the condition left empty.
GaitCheck check_gait(const Model& model, bool explain = true);

// Bounds (5.7) on x2 and (5.8) on s for a model's l1, l2, h, tau1.
struct GaitBounds {
  double reach;      // L = sqrt((l1 + l2)^2 - h^2) [m], NaN if l1 + l2 < h
  double x2_min, x2_max;  // (5.7) [m]
  double s_max;      // (5.8) [m]
};
GaitBounds gait_bounds(const Model& model);

}  // namespace pw
