// pipewalker/job/optimize_spec.hpp — [optimize]: refine a design over chosen keys.
#pragma once

#include <string>
#include <vector>

#include "core/words.hpp"
#include "job/goal_spec.hpp"

namespace pw {

// The local, derivative-free methods (optim/ maps them onto NLopt's algorithms).
enum class OptimizeMethod { Cobyla, NelderMead, Bobyqa, Sbplx };
PW_ENUM_WORDS(OptimizeMethod, "cobyla", "neldermead", "bobyqa", "sbplx");

struct OptimizeVariable {
  std::string key;
  double lower = 0, upper = 0;
};

struct OptimizeSpec {
  bool present = false;
  OptimizeMethod method = OptimizeMethod::Cobyla;
  std::vector<OptimizeVariable> variables;
  int best = 5;                             // starts: the best K designs of a sweep file (--from)
  std::vector<std::vector<double>> starts;  // or listed points, one value per variable
  std::string starts_where;                 // "FILE:LINE:COL: optimize.starts", for messages
  double xtol_rel = 1e-6;
  double ftol_rel = 1e-9;
  int max_evaluations = 2000;
  GoalObjective objective;                   // objective = "V_exact" (any output or expression), sense
  std::vector<GoalConstraint> constraints;   // [ { expr, min, max }, ... ]
};

}  // namespace pw
