// pipewalker/job/question_text.hpp — the question tables' values as TOML text (job/key_text.hpp's
// writers for the rules of job/question_keys.hpp).
#pragma once

#include <string>
#include <vector>

#include "job/define_spec.hpp"
#include "job/goal_spec.hpp"
#include "job/key_text.hpp"
#include "job/pareto_spec.hpp"
#include "job/question_keys.hpp"

namespace pw {

// { motor = 1.0, "robot.a1" = "robot.l1 / 2" }: the variables, then the derived keys in their
// order of evaluation (a define.NAME by its NAME).
OptText value_text(const DefineSpec& d, rule::Define, TextMode = TextMode::Full);
OptText value_text(const GoalObjective& o, rule::Expr, TextMode = TextMode::Full);
OptText value_text(const std::vector<GoalConstraint>& c, rule::Constraints, TextMode = TextMode::Full);
OptText value_text(const ParetoSpec& p, rule::Objectives, TextMode = TextMode::Full);
OptText value_text(const ParetoSpec& p, rule::Reals, TextMode = TextMode::Full);

}  // namespace pw
