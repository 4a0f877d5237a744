// pipewalker/cli/runs.hpp — what the `speed`, `simulate`, `sweep` and `optimize` commands compute, apart
// from their command lines: the executable and the Python module (python/) call the same code,
// so both give the same results, files and messages.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/job.hpp"
#include "sweep/run.hpp"

namespace pw::cli {

// `speed`: V of the job's design (make_model + max_speed with margins), timed.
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

// `simulate`: one step of the job's design at `speed` > 0. Throws InputError for a bad speed or a
// step that leaves the reach; an infeasible gait or a broken drive limit are warnings.
struct SimulateRun {
  Model model;
  StepTrajectory step;
  std::vector<std::string> warnings;  // without the "pipewalker: warning: " prefix
};
SimulateRun simulate_job(const Job& job, double speed);
// The check of `speed` alone (InputError "--speed: expected a positive, finite speed ...").
void check_simulate_speed(double speed);

// `sweep` (and `sensitivity`), before any computing: `options` valid, no --set of an axis key,
// and the output (options.output, else the job's default for its shard) neither empty, nor a
// directory or ending in '/', nor the job file (even with --force), and in a writable directory;
// partial files of dead runs for it removed. Returns the output path; throws InputError.
std::string check_sweep_output(const Job& job, const SweepOptions& options);
// `sweep`: check_sweep_output, then run_sweep.
SweepSummary sweep_job(const Job& job, const SweepOptions& options);

// `optimize`: refine V_exact over the job's [optimize] variables, from the best designs of the
// sweep file `from` (or the job's starts), write /optimum into `output` (default: [output] file,
// else results/<job stem>.h5). Throws InputError.
struct OptimizeRequest {
  std::string from, output;
  bool force = false;
};
struct OptimizeRun {
  std::string output;   // the file written
  std::string json;     // what --json prints
  std::string text;     // what the command prints otherwise
  std::vector<std::string> warnings;
};
OptimizeRun optimize_job(const Job& job, const OptimizeRequest& request);

}  // namespace pw::cli
