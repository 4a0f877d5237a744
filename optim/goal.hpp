// pipewalker/optim/goal.hpp — what a study asks of a design, apart from how it is solved: the
// outputs of one design's evaluation (a DesignEvaluator the caller supplies: app/ binds the
// sweep's evaluation, so the optimiser sees exactly what a sweep stores), and the objective and
// constraints as expressions of those outputs and the design's keys (expr/design_expressions.hpp).
// Knows nothing of NLopt or pagmo.
#pragma once

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "expr/design_expressions.hpp"
#include "job/goal_spec.hpp"

namespace pw::optim {

// The named outputs of one design's evaluation. Not thread-safe: one per thread (clone()).
class DesignEvaluator {
 public:
  virtual ~DesignEvaluator() = default;
  virtual const std::vector<std::string>& output_names() const = 0;
  // `outputs` has one entry per output name.
  virtual void evaluate(const Design& design, std::span<double> outputs) = 0;
  virtual std::unique_ptr<DesignEvaluator> clone() const = 0;
};

// The goal of one study: objectives (one for optimize, 2-3 for pareto), constraints, and the
// evaluator (a prototype, cloned per thread).
struct GoalSpec {
  std::vector<GoalObjective> objectives;
  std::vector<GoalConstraint> constraints;
  std::shared_ptr<const DesignEvaluator> evaluator;
};

// One side of a constraint as c <= 0: c = min - e (for e >= min) or e - max (for e <= max).
struct ConstraintSide {
  std::size_t constraint = 0;  // index into GoalSpec::constraints
  bool is_min = true;
  double bound = 0;
  std::string name;            // "V_exact >= 0.2"
};
std::vector<ConstraintSide> constraint_sides(const GoalSpec& goal);

// c of a side for the expression's value e; a value that is not a number counts as a violation
// of 1 + |bound| (finite, so every solver can take it).
double side_value(const ConstraintSide& side, double e);

// A goal's working copy for one thread: the evaluator, the compiled expressions (objectives, then
// the constraints' expressions) and the last design evaluated.
struct GoalState {
  std::shared_ptr<const GoalSpec> spec;
  std::unique_ptr<DesignEvaluator> evaluator;
  expr::DesignExpressions expressions;
  std::vector<ConstraintSide> sides;
  std::vector<double> outputs;  // of the last design
  std::size_t feasible_output = std::numeric_limits<std::size_t>::max();  // index of "feasible", if an output
  long evaluations = 0;         // evaluator calls
  // The point of the last evaluation, for a caller that asks twice at one point (value, constraints).
  std::vector<double> at;
  bool have_at = false;
  std::string problem;          // why the design at `at` could not be built (a derived value), or ""
};
// Throws expr::ExprError for an expression naming an unknown output or key.
GoalState make_goal_state(std::shared_ptr<const GoalSpec> spec);

// Evaluates `design` into state.outputs and binds the expressions to it.
void evaluate_goal(GoalState& state, const Design& design);
// After evaluate_goal: objective k as given (not signed by its sense), and constraint side j's c.
inline double objective_value(const GoalState& s, std::size_t k) { return s.expressions.value(k); }
double side_c(const GoalState& s, std::size_t j);
// Whether the last design can walk (its "feasible" output; true without one).
bool walks(const GoalState& s);

}  // namespace pw::optim
