// pipewalker/optim/goal.cpp — see optim/goal.hpp.
#include "optim/goal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pw::optim {
namespace {
std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
}  // namespace

std::vector<ConstraintSide> constraint_sides(const GoalSpec& goal) {
  std::vector<ConstraintSide> sides;
  for (std::size_t i = 0; i < goal.constraints.size(); ++i) {
    const GoalConstraint& c = goal.constraints[i];
    if (!std::isnan(c.min)) sides.push_back({i, true, c.min, c.expr + " >= " + num(c.min)});
    if (!std::isnan(c.max)) sides.push_back({i, false, c.max, c.expr + " <= " + num(c.max)});
  }
  return sides;
}

double side_value(const ConstraintSide& side, double e) {
  if (!std::isfinite(e)) return 1.0 + std::abs(side.bound);
  return side.is_min ? side.bound - e : e - side.bound;
}

GoalState make_goal_state(std::shared_ptr<const GoalSpec> spec) {
  if (!spec || !spec->evaluator) throw std::invalid_argument("a goal needs an evaluator");
  GoalState s;
  s.evaluator = spec->evaluator->clone();
  const auto& names = s.evaluator->output_names();
  std::vector<std::string> texts;
  for (const auto& o : spec->objectives) texts.push_back(o.expr);
  for (const auto& c : spec->constraints) texts.push_back(c.expr);
  s.expressions = expr::DesignExpressions(std::move(texts), names);
  s.sides = constraint_sides(*spec);
  s.outputs.assign(names.size(), 0.0);
  const auto f = std::find(names.begin(), names.end(), "feasible");
  if (f != names.end()) s.feasible_output = std::size_t(f - names.begin());
  s.spec = std::move(spec);
  return s;
}

void evaluate_goal(GoalState& s, const Design& design) {
  s.evaluator->evaluate(design, s.outputs);
  ++s.evaluations;
  s.expressions.set(design, s.outputs);
}

double side_c(const GoalState& s, std::size_t j) {
  const ConstraintSide& side = s.sides[j];
  return side_value(side, s.expressions.value(s.spec->objectives.size() + side.constraint));
}

bool walks(const GoalState& s) {
  return s.feasible_output >= s.outputs.size() || s.outputs[s.feasible_output] != 0.0;
}

}  // namespace pw::optim
