// pipewalker/sweep/evaluate.hpp — designs evaluated as a sweep evaluates and records them: one
// loop for the chunks of a sweep and for a list of designs (the Python module's speed_many), and
// the one per-design evaluation of everything else (optimize, pareto, ...).
//
// Every design is evaluated in every scenario of the job's [scenarios] (sweep/scenarios.hpp; none:
// the design itself), each (design, scenario) alone with a per-thread workspace and its result
// written by its index, then combined (the worst scenario, the mean): the same design gives the
// same bits in a sweep file, in a list and one by one, for any thread count, and the same bits as
// running the scenarios one by one and taking the worst.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <tbb/task_arena.h>

#include "core/model.hpp"
#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "io/sweep_fields.hpp"
#include "sweep/design_points.hpp"
#include "sweep/scenarios.hpp"


namespace pw {

// V, V_exact, status and the binding limit of one design in one condition, as a sweep computes
// them (no margins, no words for a broken gait condition).
SpeedResult sweep_evaluate(const Model& model, SpeedWorkspace& ws, const std::atomic<bool>* stop = nullptr);

// Row i of `columns` from a result (codes of io/HDF5_LAYOUT.md, "A sweep"), as the design's one
// scenario: V_exact_mean = V_exact, worst_scenario = 0.
void record_result(SweepColumns& columns, std::size_t i, const SpeedResult& result);

// One design in every scenario, recorded as row i of `columns` (with [scenarios], columns.scenarios
// must be scenarios.count(): every scenario's V_exact is stored): the per-design entry point of
// whatever evaluates designs one at a time (optimize's and pareto's goals, app/design_outputs.hpp).
// Returns false when a scan was stopped by `stop`.
bool evaluate_design(const Design& design, const ScenarioSet& scenarios, SpeedWorkspace& ws, SweepColumns& columns,
                     std::size_t i, const std::atomic<bool>* stop = nullptr);

// What the evaluation loop computes beyond a sweep's results.
struct EvaluateOptions {
  bool margins = false;  // every joint's margins at V_exact (max_speed computes them after V: V unchanged)
};

// The evaluation loop: a TBB arena of `threads` threads (0: all cores; more than the cores
// allowed, up to sweep/threads.hpp's limit) with one SpeedWorkspace per thread, evaluating every
// design in `scenarios`.
class Evaluator {
 public:
  explicit Evaluator(int threads, ScenarioSet scenarios = {}, EvaluateOptions options = {});
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;
  int threads() const;
  const ScenarioSet& scenarios() const;
  tbb::task_arena& arena();  // for other work on the same threads (encoding trajectories)
  // The calling thread's workspace (for other core work on the arena's threads: steps).
  SpeedWorkspace& workspace();

  // Design i of the designs evaluated (first + row), before its scenario's keys are set.
  using DesignAt = std::function<Design(std::uint64_t i)>;
  // Called on a worker for each evaluated row, once its results are in `columns`: the model of
  // its worst scenario (the one its V is from) and that scenario's result (with [scenarios], its
  // margins only when EvaluateOptions::margins: evaluated again with them; else empty).
  using OnResult = std::function<void(std::size_t row, Model& model, const SpeedResult& result)>;
  // Evaluates designs first .. first + n - 1 into rows 0..n-1 of `columns` (resized to n; with
  // [scenarios], columns.scenarios set); `on_result` (if set) for each; `done(k)` after each
  // block of k designs. In parallel over designs x scenarios: blocks of designs whose
  // (design, scenario) pairs are evaluated in parallel, then combined. Returns false when `stop`
  // was set (or a scan stopped mid-design) before the end: rows then partly filled.
  bool run(std::uint64_t first, std::size_t n, const DesignAt& design_at, SweepColumns& columns,
           const std::atomic<bool>* stop = nullptr, const OnResult& on_result = nullptr,
           const std::function<void(std::size_t)>& done = nullptr);

  // One design in every scenario with `options` (margins, words), the scenarios in parallel:
  // every scenario's full result, the worst and the mean (as `run` combines them).
  ScenarioRun run_scenarios(const Design& design, const SpeedOptions& options);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The same serially on `ws` (one design of an optimisation: its starts run in parallel).
ScenarioRun evaluate_scenarios(const Design& design, const ScenarioSet& scenarios, SpeedWorkspace& ws,
                               const SpeedOptions& options);

// The points of a design list given as columns: design i sets keys[k] to columns[k][i], in key
// order. Keys are checked (known, numeric, no parameter twice, equal lengths) and values too
// (check_value); throws InputError naming the key and what was expected.
PointSet points_from_columns(const std::vector<std::string>& keys, const std::vector<std::vector<double>>& columns);

// Per design, leg and joint [n][8][2]: the core's margins at V_exact (SpeedResult) of its worst
// scenario, NaN where the design is infeasible: no-load speed minus |q'| [rad/s], torque slack [N m].
struct DesignMargins {
  std::vector<double> speed, torque;
};

// Evaluates every design of `points` (on `base`, in every scenario of `scenarios`) on `threads`
// TBB threads (0: all cores; sweep/threads.hpp's limit). Returns false when `stop` was set before
// the end (columns then partly filled). With `margins`, also each design's margins. A key of
// `points` that is a scenario key is refused (InputError). With [define] (`define`), each
// design's derived keys follow its values; a derived key among the points, or an undeclared
// define.* key, is refused (InputError), as is a derived value a key does not allow.
bool evaluate_design_list(const Design& base, const ScenarioSet& scenarios, const PointSet& points, int threads,
                          SweepColumns& columns, const std::atomic<bool>* stop = nullptr,
                          DesignMargins* margins = nullptr, const DefineSpec& define = {});
// The same without scenarios (each design as it is).
inline bool evaluate_design_list(const Design& base, const PointSet& points, int threads, SweepColumns& columns,
                                 const std::atomic<bool>* stop = nullptr, DesignMargins* margins = nullptr,
                                 const DefineSpec& define = {}) {
  return evaluate_design_list(base, ScenarioSet{}, points, threads, columns, stop, margins, define);
}
// The same on the job's design, in the job's [scenarios], with its [define].
bool evaluate_design_list(const Job& job, const PointSet& points, int threads, SweepColumns& columns,
                          const std::atomic<bool>* stop = nullptr, DesignMargins* margins = nullptr);

}  // namespace pw
