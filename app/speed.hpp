// pipewalker/app/speed.hpp — `speed`: V of one job's design, and the JSON `speed --json` prints.
// The application layer (app/): what each command computes apart from its command line, shared
// by the executable (cli/) and the Python module (python/), so both give the same results, files
// and messages.
#pragma once

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "io/job.hpp"
#include "sweep/scenarios.hpp"

namespace pw::app {

// V of the job's design (make_model + max_speed with margins), timed. With [scenarios]: in every
// scenario (in parallel), `model` and `result` those of the worst (sweep/scenarios.hpp).
struct SpeedRun {
  Model model;
  SpeedResult result;
  double seconds = 0.0;  // model and V (every scenario's)
  ScenarioSet scenario_set;            // the job's [scenarios]; empty without
  std::vector<SpeedResult> scenarios;  // with [scenarios]: every scenario's result, in order
  std::size_t worst_scenario = 0;
  double V_exact_mean = std::nan("");  // without [scenarios]: V_exact
};
SpeedRun speed_job(const Job& job);

// `speed --json`: one JSON object (V, V_exact, feasible, status, condition, binding, mode,
// kappa, seconds, margins), ending in a newline.
std::string speed_json(const Model& model, const SpeedResult& result, double seconds);
// The same for a run; with [scenarios] the worst scenario's, then V_exact_mean, worst_scenario
// and `scenarios`: each scenario's {scenario, point (its keys), V, V_exact, feasible, status,
// condition, binding}.
std::string speed_json(const SpeedRun& run);

// The binding limit as `speed --json` and `optimize --json` give it: {leg 1..8, joint, condition,
// phase}, or null when no limit binds.
nlohmann::ordered_json binding_json(const BindingLimit& b);

}  // namespace pw::app
