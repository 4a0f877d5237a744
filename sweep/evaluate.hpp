// pipewalker/sweep/evaluate.hpp — one design as a sweep evaluates and records it, and a list of
// designs evaluated in parallel the same way (the Python module's speed_many).
//
// A sweep and a design list share sweep_evaluate() and record_result(), so the same design gives
// the same bits in a sweep file and in a list, for any thread count: every result is written by
// its index, each design evaluated alone with a per-thread workspace.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "io/sweep_file.hpp"

namespace pw {

// V, V_exact, status and the binding limit of one design, as a sweep computes them (no margins,
// no words for a broken gait condition).
SpeedResult sweep_evaluate(const Model& model, SpeedWorkspace& ws, const std::atomic<bool>* stop = nullptr);

// Row i of `columns` from a result (codes of io/HDF5_LAYOUT.md, "A sweep").
void record_result(SweepColumns& columns, std::size_t i, const SpeedResult& result);

// One design evaluated and recorded as row i of `columns`, as a sweep does it: the one
// per-design entry point of design lists, optimize and pareto (app/design_outputs.hpp).
void evaluate_design(const Design& design, SpeedWorkspace& ws, SweepColumns& columns, std::size_t i);

// Designs given as columns of parameter values: design i is `base` with values[k][i] set on
// keys[k], in key order. Keys are checked (known, numeric, no parameter twice, equal lengths)
// and values too (check_value); throws InputError naming the key and what was expected.
struct DesignList {
  std::vector<std::string> keys;
  std::vector<std::vector<double>> values;  // [keys][n]
  std::size_t size() const { return values.empty() ? 0 : values.front().size(); }
};
void check_design_list(const DesignList& list);

// Evaluates every design of `list` on `threads` TBB threads (0: all cores). Returns false when
// `stop` was set before the end (columns then partly filled).
// With [define] (`define`), each design's derived keys follow its values; a derived key in the
// list, or an undeclared define.* key, is refused (InputError).
bool evaluate_design_list(const Design& base, const DesignList& list, int threads, SweepColumns& columns,
                          const std::atomic<bool>* stop = nullptr, const DefineSpec& define = {});

}  // namespace pw
