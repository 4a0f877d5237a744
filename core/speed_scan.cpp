// pipewalker/core/speed_scan.cpp — V by the paper's scan (section 5): the step simulated in time
// (core/step.cpp) at v_k = k dv, k = 1, 2, ..., until a limit of (5.5)-(5.6) breaks; V = v_(K-1).
// Kept as the reference the exact mode is tested against.
#include <cmath>
#include <limits>

#include "core/speed_stages.hpp"
#include "core/speed_steps.hpp"
#include "core/step.hpp"

namespace pw {

SpeedResult max_speed_scan(const Model& mo, const SpeedOptions& options) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  SpeedWorkspace ws;
  if (auto bad = detail::prepare(mo, ws, true)) return *bad;
  detail::SpeedScratch& sc = ws.scratch();
  const Design& d = mo.design;
  const bool quarter = d.solver.kappa == KappaRule::Quarter;
  SpeedResult r;
  r.feasible = true;
  r.V_exact = std::nan("");
  if (const auto rest = detail::rest_violation(mo, sc, quarter, false)) {  // v_0 = 0
    r.status = SpeedStatus::AtRest;
    r.V = 0.0;
    r.binding = *rest;
    detail::fill_margins(mo, sc, 0.0, r);
    return r;
  }
  // v_k = k dv (decimals: core/speed_steps.hpp) until a limit breaks; V = v_(K-1) (section 5).
  const DecimalStep dv = decimal_step(d.solver.dv);
  StepTrajectory last;
  for (long k = 1;; ++k) {
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      r.interrupted = true;
      r.V = std::nan("");
      return r;
    }
    const double v = step_multiple(dv, double(k));
    r.trials = int(k);
    if (v > d.solver.v_max) {
      r.status = SpeedStatus::Capped;
      r.V = step_multiple(dv, double(k - 1));
      break;
    }
    StepTrajectory step = simulate_step(mo, v);
    const LimitsCheck c = check_limits(mo, step);
    if (!c.ok) {
      r.V = step_multiple(dv, double(k - 1));
      r.status = k > 1 ? SpeedStatus::Feasible : SpeedStatus::BelowDv;
      r.binding = {c.leg, c.joint, static_cast<LimitCondition>(c.condition), c.sample,
                   double(c.sample) / d.solver.samples};
      break;
    }
    last = std::move(step);
  }
  // Margins at V, from the step simulated there.
  if (r.V > 0.0 && last.n_samples > 0) {
    for (auto& a : r.speed_margin) a = {kInf, kInf};
    for (auto& a : r.torque_margin) a = {kInf, kInf};
    for (int n = 0; n < last.n_samples; ++n)
      for (int i = 0; i < kLegs; ++i)
        for (int j = 0; j < 2; ++j) {
          const std::size_t idx = StepTrajectory::at(n, i, j);
          const EnvelopeSlack s = envelope_slack(drive_of(mo, j), last.qdot[idx], last.torque[idx]);
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], s.speed);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], s.torque);
        }
  } else {
    detail::fill_margins(mo, sc, 0.0, r);
  }
  return r;
}

}  // namespace pw
