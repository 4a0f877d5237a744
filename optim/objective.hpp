// pipewalker/optim/objective.hpp — what the optimiser maximises: V_exact over chosen parameters.
//
// Two layers, neither knowing NLopt:
//  - `Objective`: the abstract interface the adapter (nlopt_adapter.hpp) drives — maximise
//    value(x) over lower <= x <= upper subject to c(x) <= 0. Tests bind synthetic functions to it.
//  - `SpeedObjective`: V_exact (pw::max_speed_exact) over continuous keys of core/parameters.hpp,
//    with the gait constraints as c(x) <= 0 in metres, computed from core's model and gait_bounds:
//      (5.7)  x2_min - x2_k <= 0,  x2_k - x2_max <= 0   for each pair k
//      (5.8)  s - s_max <= 0
//      (3.12) h - (l1 + l2) <= 0
//      (3.14) l_j - (h - Delta) <= 0, j = 1, 2          (Delta <= h - max(l1, l2))
//    A plain struct and free functions (ensmallen style); `SpeedProblem` views it as an Objective.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "job/define_spec.hpp"
#include "optim/goal.hpp"

namespace pw::optim {

// ---- The abstract interface -------------------------------------------------------------------

class Objective {
 public:
  virtual ~Objective() = default;

  virtual std::size_t dimension() const = 0;
  virtual std::size_t constraint_count() const = 0;
  virtual std::vector<double> lower_bounds() const = 0;
  virtual std::vector<double> upper_bounds() const = 0;
  virtual std::string variable_name(std::size_t i) const;    // default "x[i]"
  virtual std::string constraint_name(std::size_t j) const;  // default "c[j]"

  // c(x), size constraint_count(); c_j <= 0 where feasible. Finite for every x in the bounds.
  virtual void constraints(std::span<const double> x, std::span<double> c) = 0;

  // The value to maximise at a point within the bounds with c(x) <= 0; nullopt where it is
  // undefined (then *why, if given, says why).
  virtual std::optional<double> value(std::span<const double> x, std::string* why) = 0;

  // No feasible point has a value below this (penalties of infeasible points go under it).
  virtual double value_floor() const = 0;

  // The last K of the constraints that move_inside does not mend (constraints on what an
  // evaluation gives): the adapter hands them to the solver (COBYLA natively, the other methods
  // through an augmented Lagrangian) and the value stays defined where only they are broken.
  virtual std::size_t solver_constraint_count() const { return 0; }

  // A point near x meant to be feasible (a continuous map for the adapter's penalty), or nullopt
  // with *why. Default: x clamped into the bounds.
  virtual std::optional<std::vector<double>> move_inside(std::span<const double> x,
                                                         std::string* why) const;
};

// Within bounds and every c_j(x) <= 0 (no tolerance). Does not call value().
bool satisfies_constraints(Objective& objective, std::span<const double> x);

// "(5.8) s <= s_max: c = 0.012" for each violated bound or constraint, "; "-separated.
std::string describe_violations(Objective& objective, std::span<const double> x);

// ---- V_exact over design parameters -----------------------------------------------------------

struct Variable {
  std::string key;      // a key of core/parameters.hpp, e.g. "robot.l2", "gait.x2", "gait.x2[1]"
  double lower, upper;  // [unit of the key]
};

// How V of a design is found: by default max_speed_exact of its model; app/ passes the sweep's
// per-design evaluation (the worst of the job's [scenarios], sweep/evaluate.hpp).
using DesignSpeed = std::function<SpeedResult(const Design& design, SpeedWorkspace& ws)>;

struct SpeedObjective {
  Design base;                              // values of everything that is not a variable
  std::vector<Variable> variables;
  std::vector<const ParameterSpec*> specs;  // one per variable
  SpeedWorkspace workspace;                 // per objective: one objective per thread
  long evaluations = 0;                     // designs evaluated (calls of `speed`)
  DesignSpeed speed;                        // no goal: V by this (empty: max_speed_exact without margins)
  DefineSpec define;                        // [define]: derived keys follow the variables
  // The goal (optim/goal.hpp): objective 0 (maximised or minimised) and constraints on outputs
  // and keys, evaluated by the goal's evaluator. Without one: V_exact by max_speed_exact.
  std::shared_ptr<GoalState> goal;
  double lowest = std::numeric_limits<double>::infinity();  // lowest signed value seen (value_floor)
};

inline constexpr std::size_t kSpeedConstraints = 2 * kPairs + 4;  // the gait's; the goal's follow

// Checks the variables (known, continuous keys; finite bounds lower < upper allowed by the key's
// rule; no key given twice, also not "gait.x2" with "gait.x2[k]"). Throws std::invalid_argument
// (also for a goal expression naming an unknown output or key).
SpeedObjective make_speed_objective(const Design& base, std::vector<Variable> variables, const DefineSpec& define = {},
                                    std::shared_ptr<const GoalSpec> goal = nullptr);

// The design at x with [define]'s derived keys; why a derived value is not allowed, or nullopt.
std::optional<std::string> build_design(const SpeedObjective& objective, std::span<const double> x, Design& out);

// The design at x (base with the variables set), and the variables' values in a design.
Design design_at(const SpeedObjective& objective, std::span<const double> x);
std::vector<double> point_of(const SpeedObjective& objective, const Design& design);

// V at x by the objective's `speed` (counts an evaluation). Gait-infeasible x gives status Infeasible.
SpeedResult evaluate(SpeedObjective& objective, std::span<const double> x);

// V_exact at x, nullopt where the gait is infeasible (*why: the condition).
std::optional<double> value(SpeedObjective& objective, std::span<const double> x,
                            std::string* why = nullptr);

// The constraints above, in metres, in the order of constraint_names, then the goal's sides
// (optim/goal.hpp: c = min - e, e - max) in their units.
std::vector<double> constraints(const SpeedObjective& objective, std::span<const double> x);
std::vector<std::string> constraint_names();
std::size_t constraint_count(const SpeedObjective& objective);
std::string constraint_name(const SpeedObjective& objective, std::size_t j);

// Bounds, constraints and core's check_gait all hold.
bool feasible(const SpeedObjective& objective, std::span<const double> x);

// x clamped into the bounds; then, when they are variables: if (3.12) is broken, l2 (else l1)
// raised so that (5.7) holds at the current s and x2; s clamped into (5.8); x2 into (5.7)'s
// interval. nullopt with *why if the result still breaks a constraint (e.g. (3.14), or one
// that only fixed parameters can mend).
std::optional<std::vector<double>> move_inside(const SpeedObjective& objective,
                                               std::span<const double> x, std::string* why);

inline long evaluations(const SpeedObjective& objective) { return objective.evaluations; }

// The Objective view of a SpeedObjective (which must outlive it).
class SpeedProblem final : public Objective {
 public:
  explicit SpeedProblem(SpeedObjective& objective) : o_(objective) {}
  std::size_t dimension() const override { return o_.variables.size(); }
  std::size_t constraint_count() const override { return optim::constraint_count(o_); }
  std::vector<double> lower_bounds() const override;
  std::vector<double> upper_bounds() const override;
  std::string variable_name(std::size_t i) const override { return o_.variables[i].key; }
  std::string constraint_name(std::size_t j) const override;
  void constraints(std::span<const double> x, std::span<double> c) override;
  std::optional<double> value(std::span<const double> x, std::string* why) override;
  double value_floor() const override;  // V_exact >= 0; a goal: below every value seen
  std::size_t solver_constraint_count() const override { return o_.goal ? o_.goal->sides.size() : 0; }
  std::optional<std::vector<double>> move_inside(std::span<const double> x,
                                                 std::string* why) const override;

 private:
  SpeedObjective& o_;
};

}  // namespace pw::optim
