// pipewalker/sweep/evaluate.hpp — designs evaluated as a sweep evaluates and records them: one
// loop for the chunks of a sweep and for a list of designs (the Python module's speed_many).
//
// Every design is evaluated alone with a per-thread workspace and its result written by its
// index (record_result), so the same design gives the same bits in a sweep file and in a list,
// for any thread count.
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


namespace pw {

// V, V_exact, status and the binding limit of one design, as a sweep computes them (no margins,
// no words for a broken gait condition).
SpeedResult sweep_evaluate(const Model& model, SpeedWorkspace& ws, const std::atomic<bool>* stop = nullptr);

// Row i of `columns` from a result (codes of io/HDF5_LAYOUT.md, "A sweep").
void record_result(SweepColumns& columns, std::size_t i, const SpeedResult& result);

// One design evaluated and recorded as row i of `columns`, as a sweep does it: the per-design
// entry point of optimize's and pareto's goals (app/design_outputs.hpp).
void evaluate_design(const Design& design, SpeedWorkspace& ws, SweepColumns& columns, std::size_t i);

// What the evaluation loop computes beyond a sweep's results.
struct EvaluateOptions {
  bool margins = false;  // every joint's margins at V_exact (max_speed computes them after V: V unchanged)
};

// The evaluation loop: a TBB arena of `threads` threads (0: all cores; more than the cores
// allowed, up to sweep/threads.hpp's limit) with one SpeedWorkspace per thread.
class Evaluator {
 public:
  explicit Evaluator(int threads, EvaluateOptions options = {});
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;
  int threads() const;
  tbb::task_arena& arena();  // for other work on the same threads (encoding trajectories)

  // Design i of the designs evaluated (first + row).
  using DesignAt = std::function<Design(std::uint64_t i)>;
  // Called on the worker for each evaluated row (the model and result it was evaluated with).
  using OnResult = std::function<void(std::size_t row, Model& model, const SpeedResult& result)>;
  // Evaluates designs first .. first + n - 1 into rows 0..n-1 of `columns` (resized to n);
  // `on_result` (if set) for each; `done(k)` after each block of k designs. Returns false when
  // `stop` was set (or a scan stopped mid-design) before the end: rows then partly filled.
  bool run(std::uint64_t first, std::size_t n, const DesignAt& design_at, SweepColumns& columns,
           const std::atomic<bool>* stop = nullptr, const OnResult& on_result = nullptr,
           const std::function<void(std::size_t)>& done = nullptr);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The points of a design list given as columns: design i sets keys[k] to columns[k][i], in key
// order. Keys are checked (known, numeric, no parameter twice, equal lengths) and values too
// (check_value); throws InputError naming the key and what was expected.
PointSet points_from_columns(const std::vector<std::string>& keys, const std::vector<std::vector<double>>& columns);

// Per design, leg and joint [n][8][2]: the core's margins at V_exact (SpeedResult), NaN where
// the design is infeasible: no-load speed minus |q'| [rad/s], torque slack [N m].
struct DesignMargins {
  std::vector<double> speed, torque;
};

// Evaluates every design of `points` (on `base`) on `threads` TBB threads (0: all cores;
// sweep/threads.hpp's limit). Returns false when `stop` was set before the end (columns then
// partly filled). With `margins`, also each design's margins. With [define] (`define`), each
// design's derived keys follow its values; a derived key among the points, or an undeclared
// define.* key, is refused (InputError), as is a derived value a key does not allow.
bool evaluate_design_list(const Design& base, const PointSet& points, int threads, SweepColumns& columns,
                          const std::atomic<bool>* stop = nullptr, DesignMargins* margins = nullptr,
                          const DefineSpec& define = {});

}  // namespace pw
