// pipewalker/app/speed.hpp — `speed`: V of one job's design, and the JSON `speed --json` prints.
// The application layer (app/): what each command computes apart from its command line, shared
// by the executable (cli/) and the Python module (python/), so both give the same results, files
// and messages.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "io/job.hpp"

namespace pw::app {

// V of the job's design (make_model + max_speed with margins), timed.
struct SpeedRun {
  Model model;
  SpeedResult result;
  double seconds = 0.0;  // model and V
};
SpeedRun speed_job(const Job& job);

// `speed --json`: one JSON object (V, V_exact, feasible, status, condition, binding, mode,
// kappa, seconds, margins), ending in a newline.
std::string speed_json(const Model& model, const SpeedResult& result, double seconds);

// The binding limit as `speed --json` and `optimize --json` give it: {leg 1..8, joint, condition,
// phase}, or null when no limit binds.
nlohmann::ordered_json binding_json(const BindingLimit& b);

}  // namespace pw::app
