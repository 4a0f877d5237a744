// pipewalker/job/pareto_spec.hpp — [pareto]: the trade-off front of two or three objectives over
// chosen keys (pipewalker pareto, pagmo2's multi-objective algorithms).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/words.hpp"
#include "job/goal_spec.hpp"
#include "job/optimize_spec.hpp"

namespace pw {

enum class ParetoMethod { Nsga2, Moead, Nspso };
PW_ENUM_WORDS(ParetoMethod, "nsga2", "moead", "nspso");

struct ParetoSpec {
  bool present = false;
  std::vector<GoalObjective> objectives;     // 2 or 3
  std::string objectives_where;
  std::vector<OptimizeVariable> variables;   // { key, lower, upper }
  std::vector<GoalConstraint> constraints;
  ParetoMethod method = ParetoMethod::Nsga2;
  int population = 64;                       // nsga2: a multiple of 4, >= 8
  int generations = 100;
  std::uint64_t seed = 0;
  std::vector<double> reference;             // hypervolume reference point, one per objective (empty: from generation 0)
  std::string reference_where;
};

}  // namespace pw
