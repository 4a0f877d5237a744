// pipewalker/io/optimize_file.hpp — `pipewalker optimize`'s HDF5 side (io/HDF5_LAYOUT.md):
// reading the best designs of a sweep file (the starts of --from) and writing /optimum.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/file_attributes.hpp"
#include "io/hdf5.hpp"
#include "io/job.hpp"

namespace pw {

// One design of a sweep grid.
struct SweepDesign {
  std::uint64_t index = 0;          // linear (C-order) grid index
  double V = 0.0, V_exact = 0.0;    // as stored [m/s]; V_exact NaN in scan mode
  std::vector<double> axis_values;  // one per axis
};

struct SweepBest {
  std::vector<std::string> axes;      // axis keys in file order
  std::uint64_t n_designs = 0;
  std::vector<SweepDesign> designs;   // by V descending, then V_exact descending, then index
};

// The best `k` designs with a finite V of the sweep file at `path` (layout "A sweep").
// Throws InputError naming the file for a missing file, another kind of file or a bad layout.
SweepBest read_sweep_best(const std::string& path, int k);

// What /optimum records (one row per start; refused starts have NaN ends and 0 evaluations).
struct OptimumRecord {
  std::string method;
  std::vector<std::string> variables;   // keys
  std::vector<std::string> units;       // one per variable
  std::vector<double> point;            // the best point
  double V_exact = 0.0, V = 0.0;        // at the best point [m/s]
  std::int64_t evaluations = 0;         // over all starts
  double seconds = 0.0;                 // wall clock of the refinement
  BindingLimit binding;                 // at the best point
  std::vector<std::vector<double>> start_points, end_points;
  std::vector<double> start_V_exact, end_V_exact;
  std::vector<std::int64_t> start_evaluations;
  std::vector<double> history_V_exact;  // every evaluation of every start, NaN where infeasible
  std::vector<std::int64_t> history_start;  // its start (0-based)
  std::vector<std::vector<double>> history_points;  // the design vector of each evaluation (or empty)
  std::string starts_from;              // "job" or the sweep file's path
  std::string objective = "V_exact", sense = "maximize";  // [optimize] objective, sense
  double objective_value = 0.0;         // at the best point, as the expression gives it
  bool feasible = true;                 // the best point keeps every constraint
  // [scenarios] at the best point (sweep/scenarios.hpp): the mean V_exact, the worst scenario (0
  // without) and every scenario's V_exact (empty without).
  double V_exact_mean = std::nan("");
  std::int32_t worst_scenario = 0;
  std::vector<double> scenario_V_exact;
};

// A group as data: its attributes and variables (a variable named as its one dimension is that
// dimension's coordinate, a dimension scale). /optimum is written from one (write_group) and the
// Python module's pw.optimize without a file hands out the same one.
struct GroupVariable {
  std::string name;
  std::vector<std::string> dims;
  std::vector<std::uint64_t> shape;
  std::variant<std::vector<double>, std::vector<std::int64_t>, std::vector<std::int32_t>, std::vector<std::string>> data;
  Attributes attrs;
};
struct GroupData {
  Attributes attrs;
  std::vector<GroupVariable> variables;
};
void write_group(hid_t group, const GroupData& data);

// /optimum's attributes and datasets (io/HDF5_LAYOUT.md); throws std::logic_error for an
// inconsistent record.
GroupData optimum_group(const OptimumRecord& record);

// /optimum into `file` (optimum_group, and the group /optimum/step holding `step`, the step of
// `model` at speed V, when `step` is given).
void write_optimum(hid_t file, const OptimumRecord& record, const Model& model, const StepTrajectory* step);

// A whole "optimize" file, atomically (refuses an existing `path` unless force).
void write_optimize_file(const std::string& path, bool force, const Job& job, const OptimumRecord& record,
                         const Model& model, const StepTrajectory* step);

}  // namespace pw
