// pipewalker/optim/refine.hpp — refine several starts of V_exact in parallel (oneTBB).
//
// Each start is one SpeedObjective (own workspace) maximised by the NLopt adapter; results are
// stored by start index, so the outcome does not depend on scheduling.
#pragma once

#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/speed_limit.hpp"
#include "optim/nlopt_adapter.hpp"
#include "optim/objective.hpp"

namespace pw::optim {

struct Start {
  Design base;             // values of the parameters that are not variables
  std::vector<double> x;   // one value per variable
  std::string origin;      // e.g. "starts[0]", "sweep design 123"
};

struct StartOutcome {
  Summary summary;          // summary.ok false: refused or failed (summary.message says why)
  SpeedResult start_result; // at summary.x0 (if the start was usable)
  SpeedResult end_result;   // at summary.x
  Design end_design;        // the design at summary.x
  long speed_evaluations = 0;  // max_speed_exact calls of this start
};

struct Refinement {
  std::vector<StartOutcome> starts;  // in the order of the starts
  int best = -1;                     // index of the best ok start (ties: lower index), -1 if none
  double seconds = 0.0;              // wall clock of the whole refinement
  long evaluations() const;          // solver evaluations over all starts
};

// Throws std::invalid_argument for bad variables or options (before any work).
// With [define] (`define`) the designs' derived keys follow the variables; with a goal, its
// objective and constraints are what is optimised (optim/goal.hpp), else V_exact, found by
// `speed` (SpeedObjective::speed; empty: max_speed_exact). The best start is the best feasible
// one, else (no start found a point keeping every constraint) the one whose point breaks them least.
Refinement refine(const std::vector<Variable>& variables, const std::vector<Start>& starts,
                  const Options& options, const DefineSpec& define = {},
                  std::shared_ptr<const GoalSpec> goal = nullptr, const DesignSpeed& speed = {});

}  // namespace pw::optim
