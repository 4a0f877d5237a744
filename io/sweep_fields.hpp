// pipewalker/io/sweep_fields.hpp — the one table of what a sweep stores per design and per step.
//
// PW_DESIGN_FIELDS: the per-design results (final, shard and chunk files): name, C++ type,
// units (UDUNITS; "1" dimensionless), long_name, flags (codes and their words, from core's
// name functions) and domain (what a valid value is; anything else is damage).
// PW_STEP_ARRAYS: the arrays of one step (a step file, /trajectories, /optimum/step): name,
// C++ type, dimensions after the leading `design` one, units, long_name.
// Everything follows from these lists: the column structs below, the file writers and readers,
// the verification on read, and the field lists of io/HDF5_LAYOUT.md (tests/sweep_layout_test
// checks the document against the table).
#pragma once

#include <cstdint>
#include <memory>
#include <new>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/drive_limits.hpp"
#include "core/model.hpp"
#include "core/step.hpp"
#include "io/large_buffer.hpp"

namespace pw {

// Valid values of a field: Speed: NaN or 0 <= x <= solver.v_max; Phase: NaN or 0 <= x <= 1;
// Flags: one of the flag values; Scenario: an index 0 <= x < the job's scenarios (0 without).
enum class FieldDomain { Speed, Phase, Flags, Scenario };

// Codes and their words (CF flag_values / flag_meanings).
struct FlagTable {
  std::vector<int> values;
  std::vector<std::string> meanings;  // one word each
  bool contains(int v) const;
  std::string meanings_text() const;  // space-separated
};
FlagTable no_flags();
FlagTable feasible_flags();   // 0 infeasible, 1 feasible
FlagTable status_flags();     // every SpeedStatus, words from status_name
FlagTable leg_flags();        // 0 none, 1..8 leg_1..leg_8
FlagTable joint_flags();      // -1 none, 0 hip, 1 knee (kJointLabels)
FlagTable condition_flags();  // every LimitCondition, words from condition_name

// Labels of the step coordinates (string label coordinates in every file).
inline constexpr const auto& kJointLabels = kJointNames;  // core/drive_limits.hpp
inline constexpr std::string_view kAxisLabels[] = {"x", "y"};
inline constexpr std::string_view kComponentLabels[] = {"F", "N", "Phi"};

// X(name, type, units, long_name, flags, domain)
#define PW_DESIGN_FIELDS(X)                                                                                      \
  X(V, double, "m/s", "maximum admissible speed V (multiple of solver.dv); NaN where infeasible", no_flags,        \
    FieldDomain::Speed)                                                                                         \
  X(V_exact, double, "m/s", "first speed at which a drive limit breaks; NaN where infeasible or in scan mode",   \
    no_flags, FieldDomain::Speed)                                                                               \
  X(feasible, std::uint8_t, "1", "1 where the gait is feasible", feasible_flags, FieldDomain::Flags)              \
  X(status, std::int8_t, "1", "speed status", status_flags, FieldDomain::Flags)                                   \
  X(binding_leg, std::int8_t, "1", "leg (1..8) of the binding limit, 0 none", leg_flags, FieldDomain::Flags)      \
  X(binding_joint, std::int8_t, "1", "joint of the binding limit", joint_flags, FieldDomain::Flags)               \
  X(binding_condition, std::int8_t, "1", "drive envelope condition that binds", condition_flags,                 \
    FieldDomain::Flags)                                                                                         \
  X(binding_phase, double, "1", "phase t/T at which the binding limit binds; NaN none", no_flags,                 \
    FieldDomain::Phase)                                                                                         \
  X(V_exact_mean, double, "m/s",                                                                               \
    "mean of V_exact over the scenarios (without [scenarios]: V_exact); NaN where infeasible in any or in scan "  \
    "mode", no_flags, FieldDomain::Speed)                                                                       \
  X(worst_scenario, std::int32_t, "1",                                                                          \
    "index of the scenario whose V, V_exact, status and binding limit these are (the worst; 0 without "          \
    "[scenarios])", no_flags, FieldDomain::Scenario)

// With [scenarios]: every scenario's V_exact, over the per-design dimensions and `scenario` (last).
inline constexpr std::string_view kScenarioFieldName = "V_exact_scenario";
inline constexpr std::string_view kScenarioFieldLongName =
    "V_exact of the design in each scenario; NaN where infeasible in that scenario or in scan mode";

// X(name, type, dims (after `design`), units, long_name). Dimension sizes: sample = samples + 1,
// leg = 8, joint = 2, axis = 2, component = 3.
#define PW_STEP_ARRAYS(X)                                                                                          \
  X(t, double, "sample", "s", "time t = n T / samples")                                                            \
  X(q, double, "sample leg joint", "rad", "joint angles q1 (hip), q2 (knee, relative) (1.5)")                     \
  X(qdot, double, "sample leg joint", "rad/s", "joint angular velocities")                                         \
  X(qddot, double, "sample leg joint", "rad/s^2", "joint angular accelerations")                                   \
  X(torque, double, "sample leg joint", "N m", "drive torques M1 (hip), M2 (knee) (2.16)")                         \
  X(foot, double, "sample leg axis", "m", "foot position (x_i, y_i) in the leg frame (3.10), (3.11)")              \
  X(reaction, double, "sample leg component", "N", "wall force (F, N, Phi) on the foot in the leg frame (4.9)-(4.22)") \
  X(supporting, std::uint8_t, "sample leg", "1", "1 while the leg carries load (support phase), 0 while it swings")

// The table as data (for writers, readers and the layout test).
struct DesignFieldInfo {
  std::string_view name, type, units, long_name;
  FlagTable (*flags)();
  FieldDomain domain;
};
std::span<const DesignFieldInfo> design_fields();

struct StepArrayInfo {
  std::string_view name, type, dims, units, long_name;
};
std::span<const StepArrayInfo> step_arrays();
bool is_step_array(std::string_view name);  // one of PW_STEP_ARRAYS (per sample), not a per-design array
// Sizes of a step array's dims (after `design`) for `n_samples` rows.
std::vector<std::uint64_t> step_array_shape(const StepArrayInfo& a, int n_samples);
std::vector<std::string> split_words(std::string_view s);

// Derived values stored with each step (what make_model resolves), in this order.
inline constexpr std::string_view kDerivedNames[] = {"h", "lift", "a2", "b2", "I2"};
inline constexpr std::string_view kDerivedUnits[] = {"m", "m", "m", "m", "kg m^2"};
inline constexpr std::size_t kDerivedCount = 5;
std::size_t parameter_count();  // rows of core/parameters.hpp's table

// Per-design results of consecutive designs.
struct SweepColumns {
#define PW_X(name, type, ...) std::vector<type> name;
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  // With [scenarios] (scenarios = k > 0): V_exact of row i in scenario j at [i k + j]; empty without.
  std::size_t scenarios = 0;
  std::vector<double> V_exact_scenario;  // (rows, scenarios)
  void resize(std::size_t n);  // every field to n rows, V_exact_scenario to n * scenarios
  std::size_t size() const { return V.size(); }
};

// A design's results as named outputs (the names objectives, constraints and study outputs may
// use): one per field of PW_DESIGN_FIELDS, in the table's order. V, V_exact (every field of the
// Speed domain) of a design that cannot walk count 0 here, as for [sensitivity] output = "V":
// `feasible` tells walking designs apart.
const std::vector<std::string>& design_output_names();
// Row i of `columns` as those outputs (out: one per name).
void output_row(const SweepColumns& columns, std::size_t i, std::span<double> out);

// Why `c` is not valid (a value outside its field's domain, V and feasible disagreeing, V_exact not
// the worst scenario's), or nullopt. `row0` numbers the rows in the message.
std::optional<std::string> check_columns(const SweepColumns& c, double v_max, std::uint64_t row0 = 0);

// A step array of a sweep's chunk: every value is written next (simulated in place), and the
// arrays are large (io/large_buffer.hpp).
template <class T>
using StepArray = LargeBuffer<T>;

// Steps of several designs, stacked (the /trajectories group), each with the values its design
// was evaluated with (handed over by whoever evaluated it).
struct StackedSteps {
  int n_samples = 0;                   // rows per step (samples + 1)
  std::vector<std::uint64_t> design;   // design index of each step
  std::vector<double> speed;           // [K] V of each
#define PW_X(name, type, ...) StepArray<type> name;
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  std::vector<double> design_values;   // [K][parameter_count()]
  std::vector<double> derived_values;  // [K][kDerivedCount]
  std::size_t count() const { return design.size(); }
  // Appends the step of design `index`, evaluated with `model`.
  void append(std::uint64_t index, const Model& model, const StepTrajectory& step);
  // In place (no copies): `k` rows of `n_samples` (what was there is gone, values unset), then
  // row r's design, speed and values (set_row) and its step arrays (simulate_step into row(r)),
  // distinct rows by any thread.
  void resize(std::size_t k, int n_samples);
  void set_row(std::size_t r, std::uint64_t index, const Model& model, double v);
  StepSpans row(std::size_t r);
  void append(const StackedSteps& other, std::size_t i);  // step i of other
  void clear();
  // Keeps the steps at positions `keep` (in that order).
  void select(const std::vector<std::size_t>& keep);
};

// Why `s` is not valid (design index >= n_designs or not ascending when `ascending`, speed
// outside [0, v_max], supporting not 0/1, sizes inconsistent), or nullopt.
std::optional<std::string> check_steps(const StackedSteps& s, std::uint64_t n_designs, double v_max, bool ascending);
// The same for all but the step arrays (their sizes and values not looked at).
std::optional<std::string> check_step_rows(const StackedSteps& s, std::uint64_t n_designs, double v_max, bool ascending);

}  // namespace pw
