// pipewalker/job/goal_spec.hpp — what a study asks of a design: objectives and constraints as
// expressions (expr/expression.hpp) over the outputs of a design's evaluation (V, V_exact,
// feasible, status, ...: the per-design fields a sweep stores) and any key (design parameters,
// define.*). Used by [optimize] (one objective) and [pareto] (two or three).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/words.hpp"

namespace pw {

enum class Sense { Maximize, Minimize };
PW_ENUM_WORDS(Sense, "maximize", "minimize");

struct GoalObjective {
  std::string expr = "V_exact";
  Sense sense = Sense::Maximize;
  std::string where;  // "FILE:LINE:COL: KEY", for messages; empty for the default
};

// expr >= min and/or expr <= max (NaN: that side open; at least one given).
struct GoalConstraint {
  std::string expr;
  double min = std::nan(""), max = std::nan("");
  std::string where;  // "FILE:LINE:COL: KEY[i]", for messages
};

}  // namespace pw
