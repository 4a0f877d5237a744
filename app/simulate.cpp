// simulate_job: one step of a job's design at a given speed (app/).
#include <cmath>
#include <cstdio>
#include <string>

#include "app/simulate.hpp"
#include "core/drive_limits.hpp"
#include "core/gait.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "sweep/evaluate.hpp"

namespace pw::app {

void check_simulate_speed(double speed) {
  char v[64];
  std::snprintf(v, sizeof v, "%g", speed);
  if (!std::isfinite(speed) || speed <= 0.0)
    throw InputError(std::string("--speed: expected a positive, finite speed in m/s, got ") + v);
}

SimulateRun simulate_job(const Job& job, double speed) {
  check_simulate_speed(speed);
  char v[64];
  std::snprintf(v, sizeof v, "%g", speed);
  // With [scenarios]: the worst scenario (the one the design's V comes from, as a sweep stores
  // its step), said in a warning.
  const ScenarioSet scenarios = scenario_set(job);
  std::size_t worst = 0;
  if (scenarios.present()) {
    SpeedWorkspace ws;
    worst = evaluate_scenarios(job.design, scenarios, ws, {.margins = false, .explain = false}).worst;
  }
  SimulateRun run{make_model(scenarios.apply(job.design, worst)), {}, {}};
  if (scenarios.present())
    run.warnings.push_back("the job has " + std::to_string(scenarios.count()) + " [scenarios]: simulating scenario " +
                           std::to_string(worst) + " (" + scenarios.describe(worst) + "), the worst");
  const Model& model = run.model;

  const GaitCheck gait = check_gait(model);
  if (!gait.feasible) run.warnings.push_back("the gait is infeasible (" + gait.condition + "); simulating anyway");

  SpeedWorkspace ws;
  run.step = scaled_step(model, speed, ws);  // the step a sweep stores at this speed
  if (!run.step.ok) throw InputError(job.path + ": cannot simulate at v = " + v + " m/s: " + run.step.problem);

  const LimitsCheck limits = check_limits(model, run.step, kRoundingTolerance);  // at V_exact: equality, up to rounding
  if (!limits.ok && limits.leg >= 0) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "drive limits broken at v = %g m/s: leg %d %s, %s, at t/T = %.4g", speed,
                  limits.leg + 1, joint_name(limits.joint).data(),
                  std::string(word(static_cast<LimitCondition>(limits.condition))).c_str(),
                  double(limits.sample) / double(model.design.solver.samples));
    run.warnings.push_back(buf);
  }
  return run;
}

}  // namespace pw::app
