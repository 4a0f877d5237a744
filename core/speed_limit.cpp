// pipewalker/core/speed_limit.cpp — V(design): the exact mode's stages in order, the status of a
// result, and the solver settings' check. The stages: core/speed_stages.hpp; the scan:
// core/speed_scan.cpp.
#include "core/speed_limit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/gait.hpp"
#include "core/speed_steps.hpp"
#include "core/speed_stages.hpp"

namespace pw {

// ---- workspace ------------------------------------------------------------------------------

SpeedWorkspace::SpeedWorkspace() : scratch_(std::make_unique<detail::SpeedScratch>()) {}
SpeedWorkspace::~SpeedWorkspace() = default;
SpeedWorkspace::SpeedWorkspace(const SpeedWorkspace&) : SpeedWorkspace() {}
SpeedWorkspace& SpeedWorkspace::operator=(const SpeedWorkspace&) { return *this; }
SpeedWorkspace::SpeedWorkspace(SpeedWorkspace&& o) noexcept : scratch_(std::move(o.scratch_)) {}
SpeedWorkspace& SpeedWorkspace::operator=(SpeedWorkspace&& o) noexcept {
  std::swap(scratch_, o.scratch_);
  return *this;
}

// ---- settings -------------------------------------------------------------------------------

int min_samples(const Design& d) {
  // One sample inside every safety interval tau1 T needs a spacing T/N <= tau1 T.
  const double t = d.tau_ratio;
  const double need = t > 0.0 ? std::ceil(1.0 / t - 1e-9) : 0.0;
  return int(std::max(20.0, std::min(need, 1e9)));
}

std::optional<SettingsProblem> check_solver_settings(const Design& d) {
  char b[256];
  const int need = min_samples(d);
  if (d.solver.samples < need) {
    std::snprintf(b, sizeof b,
                  "%d samples per step cannot resolve the gait: at least %d are needed (one sample inside "
                  "each safety interval tau1 T = %.6g T, and never fewer than 20)",
                  d.solver.samples, need, d.tau_ratio);
    return SettingsProblem{"solver.samples", b};
  }
  if (d.solver.mode == SpeedMode::Scan && !(d.solver.v_max / d.solver.dv <= kMaxScanSteps)) {
    std::snprintf(b, sizeof b, "scan mode would try v_max / dv = %.6g / %.6g = %.3g velocity steps per design, "
                  "more than the 1e6 allowed (raise solver.dv, lower solver.v_max, or use mode \"exact\")",
                  d.solver.v_max, d.solver.dv, d.solver.v_max / d.solver.dv);
    return SettingsProblem{"solver.v_max / solver.dv", b};
  }
  if (!(d.solver.v_max / d.s <= 1e150)) {
    std::snprintf(b, sizeof b, "v_max / s = %.3g / s is beyond the solver's range (1e150 / s)", d.solver.v_max / d.s);
    return SettingsProblem{"solver.v_max / gait.s", b};
  }
  return std::nullopt;
}

// ---- results --------------------------------------------------------------------------------

namespace {

SpeedResult infeasible(std::string why) {
  SpeedResult r;
  r.status = SpeedStatus::Infeasible;
  r.feasible = false;
  r.V = std::nan("");
  r.V_exact = std::nan("");
  r.condition = std::move(why);
  return r;
}

}  // namespace

namespace detail {

std::optional<SpeedResult> prepare(const Model& mo, SpeedWorkspace& ws, bool explain) {
  const GaitCheck gc = check_gait(mo, explain);
  if (!gc.feasible) return infeasible(gc.condition);
  SpeedScratch& sc = ws.scratch();
  if (!build_tables(mo, ws)) {
    if (!explain) return infeasible("");
    char b[128];
    std::snprintf(b, sizeof b, "(1.6) foot of pair %d out of reach at t/T = %.6g", sc.bad_pair + 1,
                  double(sc.bad_sample) / mo.design.solver.samples);
    return infeasible(b);
  }
  return std::nullopt;
}

bool build_tables(const Model& mo, SpeedWorkspace& ws) {
  if (!kinematic_pass(mo, ws)) return false;
  SpeedScratch& sc = ws.scratch();
  for (int l = 0; l < sc.n_laws; ++l) compute_motion_terms(mo, sc.laws[l]);
  build_statics(mo, sc);
  return true;
}

}  // namespace detail

// ---- exact mode -----------------------------------------------------------------------------

SpeedResult max_speed_exact(const Model& mo, SpeedWorkspace& ws, const SpeedOptions& options) {
  using namespace detail;
  const Design& d = mo.design;
  if (auto bad = prepare(mo, ws, options.explain)) return *bad;
  SpeedScratch& sc = ws.scratch();
  const bool quarter = d.solver.kappa == KappaRule::Quarter;
  SpeedResult r;
  r.feasible = true;
  r.trials = 1;
  Candidate best;
  best.u = d.solver.v_max / d.s;  // the cap, in u = v/s
  speed_limit_bound(mo, sc, best);  // (5.5)
  // The screen at that bound: which columns can break on [0, U], at rest included.
  if (quarter) {
    screen_quarter(mo, sc, best.u);
  } else {
    build_rest_forces(mo, sc);
    screen_minmax(mo, sc, best.u);
  }
  if (const auto rest = rest_violation(mo, sc, quarter, true)) {
    r.status = SpeedStatus::AtRest;
    r.V = r.V_exact = 0.0;
    r.binding = *rest;
    if (options.margins) fill_margins(mo, sc, 0.0, r);
    return r;
  }
  best = quarter ? solve_quarter(mo, sc, best) : solve_minmax(mo, sc, best);  // (5.6)
  if (best.binding.leg < 0) {
    r.status = SpeedStatus::Capped;
    r.V_exact = r.V = d.solver.v_max;
    best.u = d.solver.v_max / d.s;
  } else {
    r.V_exact = best.u * d.s;
    r.V = floor_to_step(r.V_exact, d.solver.dv);  // the largest multiple of dv not above V_exact, as a decimal
    r.status = r.V > 0.0 || r.V_exact <= 0.0 ? SpeedStatus::Feasible : SpeedStatus::BelowDv;
    r.binding = best.binding;
  }
  if (options.margins) fill_margins(mo, sc, best.u, r);
  return r;
}

SpeedResult max_speed(const Model& mo, SpeedWorkspace& ws, const SpeedOptions& options) {
  return mo.design.solver.mode == SpeedMode::Scan ? max_speed_scan(mo, options) : max_speed_exact(mo, ws, options);
}

SpeedResult max_speed(const Model& mo) {
  SpeedWorkspace ws;
  return max_speed(mo, ws);
}

}  // namespace pw
