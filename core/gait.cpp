#include "core/gait.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace pw {
namespace {
std::string pair_name(int k) {
  static const char* names[] = {"(1,2)", "(3,4)", "(5,6)", "(7,8)"};
  return names[k];
}
std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
// Allowed slack in a gait inequality: round-off of grid values that sit on a bound.
constexpr double kGaitTol = 1e-12;
}  // namespace

FootState foot_law_phase(const Model& mo, int pair, double ph) { return foot_law_at(mo, mo.design.x2[pair], ph); }

FootState foot_law_at(const Model& mo, double x2, double ph) { return foot_law(foot_law_of(mo, x2), ph); }

FootState foot_law_time(const Model& mo, int pair, double t, double v) {
  // Written in time exactly as (3.6), (3.10), (3.11), (3.9); t is the leg's own time in [0, T).
  const double s = mo.design.s, x2 = mo.design.x2[pair];
  const double T = s / v, tau = mo.tau1 * T;
  const double x1 = x2 - s / 2.0;
  const double w = s / ((T / 4.0 - tau) * (T / 4.0 - tau));  // (3.9)
  FootState f{};
  f.y = -mo.h;
  if (t < 0.5 * T) {  // (3.6)
    f.x = x2 - v * t;
    f.dx = -v;
    f.supporting = true;
    return f;
  }
  if (t <= 0.5 * T + tau) {
    f.x = x1 - v * (t - T / 2.0);
    f.dx = -v;
  } else if (t <= 0.75 * T) {
    f.x = x1 - v * (t - T / 2.0) + w * (t - T / 2.0 - tau) * (t - T / 2.0 - tau) / 2.0;
    f.dx = -v + w * (t - T / 2.0 - tau);
    f.ddx = w;
  } else if (t <= T - tau) {
    f.x = x1 - v * (t - 3.0 * T / 2.0) - w * (t - T + tau) * (t - T + tau) / 2.0;
    f.dx = -v - w * (t - T + tau);
    f.ddx = -w;
  } else {
    f.x = x1 - v * (t - 3.0 * T / 2.0);
    f.dx = -v;
  }
  if (t >= 0.5 * T + tau && t <= T - tau) {  // (3.11)
    const double k = std::numbers::pi / (T / 4.0 - tau);
    const double Delta = mo.lift;
    f.y = -mo.h + Delta / 2.0 * (1.0 - std::cos(k * (t - T / 2.0 - tau)));
    f.dy = Delta / 2.0 * k * std::sin(k * (t - T / 2.0 - tau));
    f.ddy = Delta / 2.0 * k * k * std::cos(k * (t - T / 2.0 - tau));
  }
  return f;
}

GaitBounds gait_bounds(const Model& mo) {
  const Design& d = mo.design;
  const double t = mo.tau1;
  GaitBounds b{};
  const double reach2 = (d.l1 + d.l2) * (d.l1 + d.l2) - mo.h * mo.h;
  b.reach = reach2 >= 0.0 ? std::sqrt(reach2) : std::nan("");
  b.x2_min = -b.reach + d.s * (16 * t * t + 24 * t + 17) / 32.0;  // (5.7)
  b.x2_max = b.reach - d.s * (16 * t * t + 24 * t + 1) / 32.0;
  b.s_max = 32.0 * b.reach / ((3 + 4 * t) * (3 + 4 * t));         // (5.8)
  return b;
}

GaitCheck check_gait(const Model& mo, bool explain) {
  const Design& d = mo.design;
  GaitCheck c;
  // The words are formatted only when asked for: sweeps check millions of designs.
  auto fail = [&](auto&& why) {
    c.feasible = false;
    if (explain) c.condition = why();
    return c;
  };
  if (mo.h <= 0.0) return fail([&] { return "(3.1) clearance h = rho - d = " + fmt(mo.h) + " m is not positive"; });
  if (d.l1 + d.l2 < mo.h * (1 - kGaitTol))
    return fail([&] {
      return "(3.12) l1 + l2 = " + fmt(d.l1 + d.l2) + " m is below the clearance h = " + fmt(mo.h) + " m";
    });
  // (3.14) with (3.17): some Delta1 > 0 with Delta <= Delta1 <= h - max(l1, l2).
  const double room = mo.h - std::max(d.l1, d.l2);
  if (room <= 0.0)
    return fail([&] {
      return "(3.14) max(l1, l2) = " + fmt(std::max(d.l1, d.l2)) + " m is not below h = " + fmt(mo.h) + " m";
    });
  if (!(mo.lift > 0.0))
    return fail([&] { return "(3.11) swing height Delta = " + fmt(mo.lift) + " m is not positive"; });
  if (mo.lift > room * (1 + kGaitTol))
    return fail([&] {
      return "(3.14)/(3.17) swing height Delta = " + fmt(mo.lift) + " m exceeds h - max(l1, l2) = " + fmt(room) + " m";
    });
  const GaitBounds b = gait_bounds(mo);
  const double tol = kGaitTol * std::max(1.0, b.reach);
  if (d.s > b.s_max + tol)
    return fail([&] { return "(5.8) step length s = " + fmt(d.s) + " m exceeds " + fmt(b.s_max) + " m"; });
  for (int k = 0; k < kPairs; ++k) {
    if (d.x2[k] < b.x2_min - tol)
      return fail([&] {
        return "(5.7) x2 of pair " + pair_name(k) + " = " + fmt(d.x2[k]) + " m is below " + fmt(b.x2_min) + " m";
      });
    if (d.x2[k] > b.x2_max + tol)
      return fail([&] {
        return "(5.7) x2 of pair " + pair_name(k) + " = " + fmt(d.x2[k]) + " m is above " + fmt(b.x2_max) + " m";
      });
  }
  return c;
}

}  // namespace pw
