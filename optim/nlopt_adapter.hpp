// pipewalker/optim/nlopt_adapter.hpp — maximise an Objective with NLopt's derivative-free solvers.
//
// Options (validated once) in, Summary out, in the manner of Ceres's Solver::Options/Summary.
//  - COBYLA (LN_COBYLA): bounds and c(x) <= 0 native (add_inequality_mconstraint).
//  - Nelder-Mead (LN_NELDERMEAD), BOBYQA (LN_BOBYQA), Subplex (LN_SBPLX): bounds only; c(x) <= 0
//    through a feasible-domain mapping. The value of an infeasible x is undefined, so the solver
//    sees  f(P(x)) - w |x - P(x)|  with P = Objective::move_inside (feasible, near x), or, where P
//    fails, value_floor - w (1 + violation). Either is below the value of some feasible point, so
//    the penalised maximum is the constrained one for any w > 0.
//    COBYLA's objective sees the same extension at the infeasible points it visits.
//  - The solver's constraints (Objective::solver_constraint_count: constraints on an evaluation's
//    outputs, which move_inside cannot mend): COBYLA natively, the others through NLopt's
//    augmented Lagrangian (AUGLAG, the method as its subsidiary). Where only they are broken the
//    solver sees the true value. No point keeping them all: the one breaking them least is
//    reported, with feasible = false and its violation.
// Restarts from the best point (Options::restarts) while they improve it help NM and BOBYQA past
// kinks. The reported point is the best feasible point evaluated (bounds, c(x) <= 0 with no tolerance,
// value defined), re-checked at the end; a start outside the feasible set is moved in by
// move_inside or refused with a message.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "job/optimize_spec.hpp"  // the methods and their words (no NLopt)
#include "optim/objective.hpp"

namespace pw::optim {

using Method = OptimizeMethod;

struct Options {
  Method method = Method::Cobyla;
  double xtol_rel = 1e-6;        // relative step tolerance (> 0, or 0 to disable)
  double ftol_rel = 1e-9;        // relative value tolerance (>= 0)
  int max_evaluations = 2000;    // solver calls of the objective (>= 1)
  double max_seconds = 0.0;      // wall-clock budget per run, 0: none
  double initial_step = 0.05;    // first step, as a fraction of each variable's bound width (0, 1]
  double penalty = 1.0;          // w: value units per unit of bound-normalised distance (> 0)
  int restarts = 3;              // re-runs from the best point while they improve it (>= 0)
  bool record_history = true;

  // Why these options are unusable, or nullopt. maximize() refuses invalid options.
  std::optional<std::string> invalid() const;
};

struct Summary {
  bool ok = false;               // a feasible point was reported (false: start refused, or failure)
  std::string message;           // why not ok; notes (e.g. "start moved into the feasible set")
  std::string exit_reason;       // NLopt's: "xtol_reached", "ftol_reached", "maxeval_reached", ...
  Method method = Method::Cobyla;

  std::vector<double> start;     // as given
  std::vector<double> x0;        // as used (moved inside if needed)
  bool start_moved = false;
  double start_value = 0.0;      // value at x0

  std::vector<double> x;         // best feasible point evaluated (feasible), else the closest
  double value = 0.0;            // its value
  bool feasible = false;         // x keeps every constraint (false: no point found that does)
  double violation = 0.0;        // (not feasible) the sum of x's broken solver constraints' c
  bool solver_end_feasible = false;  // whether NLopt's final point was itself feasible

  int runs = 0;                  // solver runs (1 + restarts used)
  int evaluations = 0;           // solver calls of the objective, over all runs
  int value_calls = 0;           // Objective::value calls (with mapped points and re-checks)
  int infeasible_evaluations = 0;
  std::vector<double> history;   // value at each solver evaluation, NaN where infeasible
  std::vector<std::vector<double>> history_x;  // the point of each solver evaluation (with history)
  double seconds = 0.0;
};

// Maximises `objective` from `start`. Never throws for solver trouble (it shows in the Summary);
// throws std::invalid_argument for invalid options or a start of the wrong size.
Summary maximize(Objective& objective, const std::vector<double>& start, const Options& options);

}  // namespace pw::optim
