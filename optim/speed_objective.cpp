#include "optim/objective.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/gait.hpp"
#include "core/model.hpp"
#include "expr/definitions.hpp"

namespace pw::optim {
namespace {

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// "gait.x2[1]" -> "gait.x2"; other keys unchanged.
std::string_view array_base(std::string_view key) {
  const auto p = key.find('[');
  return p == std::string_view::npos ? key : key.substr(0, p);
}

constexpr std::string_view kConstraintNames[kSpeedConstraints] = {
    "(5.7) x2[0] >= x2_min", "(5.7) x2[0] <= x2_max", "(5.7) x2[1] >= x2_min",
    "(5.7) x2[1] <= x2_max", "(5.7) x2[2] >= x2_min", "(5.7) x2[2] <= x2_max",
    "(5.7) x2[3] >= x2_min", "(5.7) x2[3] <= x2_max", "(5.8) s <= s_max",
    "(3.12) l1 + l2 >= h",   "(3.14) l1 <= h - Delta", "(3.14) l2 <= h - Delta",
};

// (5.7), (5.8) from gait_bounds; below (3.12) the reach L is undefined and L = 0 is used so
// that c stays finite and continuous ((3.12) itself is then violated).
GaitBounds finite_bounds(const Model& mo) {
  GaitBounds b = gait_bounds(mo);
  if (std::isnan(b.reach)) {
    const double t = mo.tau1, s = mo.design.s;
    b.reach = 0.0;
    b.x2_min = s * (16 * t * t + 24 * t + 17) / 32.0;
    b.x2_max = -s * (16 * t * t + 24 * t + 1) / 32.0;
    b.s_max = 0.0;
  }
  return b;
}

}  // namespace

// ---- SpeedObjective ---------------------------------------------------------------------------

SpeedObjective make_speed_objective(const Design& base, std::vector<Variable> variables, const DefineSpec& define,
                                    std::shared_ptr<const GoalSpec> goal) {
  if (variables.empty()) throw std::invalid_argument("no optimisation variables");
  SpeedObjective o;
  o.base = base;
  o.define = define;
  for (const auto& v : variables)
    if (const Definition* def = define.definition_of(v.key))
      throw std::invalid_argument("\"" + v.key + "\" is derived by [define] (" + def->where + "): it cannot be a variable");
  if (goal) {
    try {
      o.goal = std::make_shared<GoalState>(make_goal_state(std::move(goal)));
    } catch (const expr::ExprError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  for (std::size_t i = 0; i < variables.size(); ++i) {
    const Variable& v = variables[i];
    const ParameterSpec* spec = find_parameter(v.key);
    if (!spec) throw std::invalid_argument("unknown parameter key \"" + v.key + "\"");
    if (spec->rule == ValueRule::Sign || spec->rule == ValueRule::PositiveInteger)
      throw std::invalid_argument("\"" + v.key + "\" is not continuous (" +
                                  std::string(describe_rule(spec->rule)) + ")");
    if (v.key.rfind("solver.", 0) == 0)
      throw std::invalid_argument("\"" + v.key + "\" is a solver setting, not a design parameter");
    if (!(std::isfinite(v.lower) && std::isfinite(v.upper) && v.lower < v.upper))
      throw std::invalid_argument("bounds of \"" + v.key + "\" must be finite with lower < upper, got [" +
                                  fmt(v.lower) + ", " + fmt(v.upper) + "]");
    for (double b : {v.lower, v.upper})
      if (auto why = check_value(*spec, b))
        throw std::invalid_argument("bound " + fmt(b) + " of \"" + v.key + "\" " + *why);
    for (std::size_t j = 0; j < i; ++j) {
      const std::string& w = variables[j].key;
      const bool same = w == v.key;
      const bool overlap = array_base(w) == array_base(v.key) &&
                           (w.find('[') == std::string::npos || v.key.find('[') == std::string::npos);
      if (same || overlap)
        throw std::invalid_argument("variables \"" + w + "\" and \"" + v.key + "\" set the same parameter");
    }
    o.specs.push_back(spec);
  }
  o.variables = std::move(variables);
  return o;
}

std::optional<std::string> build_design(const SpeedObjective& o, std::span<const double> x, Design& d) {
  d = o.base;
  for (std::size_t i = 0; i < o.specs.size(); ++i) o.specs[i]->set(d, x[i]);
  return apply_definitions(o.define, d);
}

Design design_at(const SpeedObjective& o, std::span<const double> x) {
  Design d;
  (void)build_design(o, x, d);
  return d;
}

namespace {

// The goal evaluated at x (once per point: value and constraints ask at the same x). False when
// the design cannot be built (a derived value its key does not allow: goal->problem says why).
bool goal_at(const SpeedObjective& o, std::span<const double> x) {
  GoalState& g = *o.goal;
  if (g.have_at && std::equal(g.at.begin(), g.at.end(), x.begin(), x.end())) return g.problem.empty();
  g.at.assign(x.begin(), x.end());
  g.have_at = true;
  Design d;
  if (auto why = build_design(o, x, d)) {
    g.problem = *why;
    return false;
  }
  g.problem.clear();
  evaluate_goal(g, d);
  return true;
}

}  // namespace

std::vector<double> point_of(const SpeedObjective& o, const Design& design) {
  std::vector<double> x;
  for (const auto* spec : o.specs) x.push_back(spec->get(design));
  return x;
}

SpeedResult evaluate(SpeedObjective& o, std::span<const double> x) {
  ++o.evaluations;
  if (o.speed) return o.speed(design_at(o, x), o.workspace);
  const Model mo = make_model(design_at(o, x));
  return max_speed_exact(mo, o.workspace, {.margins = false});
}

std::optional<double> value(SpeedObjective& o, std::span<const double> x, std::string* why) {
  if (o.goal) {
    GoalState& g = *o.goal;
    if (!goal_at(o, x)) {
      if (why) *why = g.problem;
      return std::nullopt;
    }
    if (!walks(g)) {
      if (why) {
        const GaitCheck c = check_gait(make_model(design_at(o, x)));
        *why = c.condition.empty() ? std::string("infeasible") : c.condition;
      }
      return std::nullopt;
    }
    const double e = objective_value(g, 0);
    if (!std::isfinite(e)) {
      if (why) *why = "the objective " + g.spec->objectives[0].expr + " is not a number here";
      return std::nullopt;
    }
    const double v = g.spec->objectives[0].sense == Sense::Maximize ? e : -e;
    o.lowest = std::min(o.lowest, v);
    return v;
  }
  const SpeedResult r = evaluate(o, x);
  if (r.status == SpeedStatus::Infeasible || !std::isfinite(r.V_exact)) {
    if (why) *why = r.condition.empty() ? std::string("infeasible") : r.condition;
    return std::nullopt;
  }
  return r.V_exact;
}

std::vector<std::string> constraint_names() {
  return std::vector<std::string>(std::begin(kConstraintNames), std::end(kConstraintNames));
}

std::vector<double> constraints(const SpeedObjective& o, std::span<const double> x) {
  const Model mo = make_model(design_at(o, x));
  const Design& d = mo.design;
  const GaitBounds b = finite_bounds(mo);
  std::vector<double> c(kSpeedConstraints);
  for (int k = 0; k < kPairs; ++k) {
    c[2 * k] = b.x2_min - d.x2[k];      // (5.7)
    c[2 * k + 1] = d.x2[k] - b.x2_max;
  }
  c[8] = d.s - b.s_max;                 // (5.8)
  c[9] = mo.h - (d.l1 + d.l2);          // (3.12)
  c[10] = d.l1 - (mo.h - mo.lift);      // (3.14)
  c[11] = d.l2 - (mo.h - mo.lift);
  if (o.goal) {
    const bool built = goal_at(o, x);
    for (std::size_t j = 0; j < o.goal->sides.size(); ++j)
      c.push_back(built ? side_c(*o.goal, j) : 1.0 + std::abs(o.goal->sides[j].bound));
  }
  return c;
}

std::size_t constraint_count(const SpeedObjective& o) { return kSpeedConstraints + (o.goal ? o.goal->sides.size() : 0); }

std::string constraint_name(const SpeedObjective& o, std::size_t j) {
  if (j < kSpeedConstraints) return std::string(kConstraintNames[j]);
  return o.goal->sides[j - kSpeedConstraints].name;
}

bool feasible(const SpeedObjective& o, std::span<const double> x) {
  if (x.size() != o.variables.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= o.variables[i].lower && x[i] <= o.variables[i].upper)) return false;
  for (double v : constraints(o, x))
    if (!(v <= 0.0)) return false;
  return check_gait(make_model(design_at(o, x))).feasible;
}

std::optional<std::vector<double>> move_inside(const SpeedObjective& o, std::span<const double> x,
                                               std::string* why) {
  std::vector<double> y(x.begin(), x.end());
  if (y.size() != o.variables.size()) {
    if (why) *why = "expected " + std::to_string(o.variables.size()) + " values, got " + std::to_string(y.size());
    return std::nullopt;
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (!std::isfinite(y[i])) {
      if (why) *why = o.variables[i].key + " is not finite";
      return std::nullopt;
    }
    y[i] = std::clamp(y[i], o.variables[i].lower, o.variables[i].upper);
  }
  // (3.12) broken: raise l2 (else l1) so that the reach L meets (5.7) at the current s and x2,
  // l1 + l2 = sqrt(h^2 + L^2). Only then: a start that reaches the wall keeps its l1, l2.
  for (const char* key : {"robot.l2", "robot.l1"}) {
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (o.variables[i].key != key) continue;
      const Model mo = make_model(design_at(o, y));
      const Design& d = mo.design;
      if (!(mo.h - (d.l1 + d.l2) > 0.0)) continue;
      const double t = mo.tau1;
      const double A = (16 * t * t + 24 * t + 1) / 32.0, B = (16 * t * t + 24 * t + 17) / 32.0;  // (5.7)
      double need = 0.0;
      for (double x2 : d.x2) need = std::max({need, x2 + d.s * A, d.s * B - x2});
      const double other = std::string_view(key) == "robot.l2" ? d.l1 : d.l2;
      y[i] = std::clamp(std::hypot(mo.h, need) - other, o.variables[i].lower, o.variables[i].upper);
    }
  }
  // (5.8) next: the (5.7) interval depends on s and is empty above s_max.
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (o.variables[i].key != "gait.s") continue;
    const GaitBounds b = finite_bounds(make_model(design_at(o, y)));
    y[i] = std::clamp(std::min(y[i], b.s_max), o.variables[i].lower, o.variables[i].upper);
  }
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (array_base(o.variables[i].key) != "gait.x2") continue;
    const GaitBounds b = finite_bounds(make_model(design_at(o, y)));
    if (b.x2_min <= b.x2_max) y[i] = std::clamp(y[i], b.x2_min, b.x2_max);
    y[i] = std::clamp(y[i], o.variables[i].lower, o.variables[i].upper);
  }
  const std::vector<double> c = constraints(o, y);
  std::string broken;
  for (std::size_t j = 0; j < kSpeedConstraints; ++j)  // the goal's constraints are the solver's to meet
    if (!(c[j] <= 0.0)) broken += (broken.empty() ? "" : "; ") + std::string(kConstraintNames[j]) + " violated by " + fmt(c[j]) + " m";
  if (broken.empty()) {
    const GaitCheck g = check_gait(make_model(design_at(o, y)));
    if (!g.feasible) broken = g.condition;
  }
  if (!broken.empty()) {
    if (why) *why = broken;
    return std::nullopt;
  }
  return y;
}

// ---- SpeedProblem -----------------------------------------------------------------------------

std::vector<double> SpeedProblem::lower_bounds() const {
  std::vector<double> v;
  for (const auto& var : o_.variables) v.push_back(var.lower);
  return v;
}
std::vector<double> SpeedProblem::upper_bounds() const {
  std::vector<double> v;
  for (const auto& var : o_.variables) v.push_back(var.upper);
  return v;
}
std::string SpeedProblem::constraint_name(std::size_t j) const { return optim::constraint_name(o_, j); }
double SpeedProblem::value_floor() const {
  if (!o_.goal) return 0.0;
  const GoalObjective& obj = o_.goal->spec->objectives[0];
  if ((obj.expr == "V_exact" || obj.expr == "V") && obj.sense == Sense::Maximize) return 0.0;
  // Below every value seen (the start's included): a penalty under it is below the best point.
  const double lo = std::isfinite(o_.lowest) ? o_.lowest : 0.0;
  return lo - 1.0 - std::abs(lo);
}
void SpeedProblem::constraints(std::span<const double> x, std::span<double> c) {
  const auto v = optim::constraints(o_, x);
  std::copy(v.begin(), v.end(), c.begin());
}
std::optional<double> SpeedProblem::value(std::span<const double> x, std::string* why) {
  return optim::value(o_, x, why);
}
std::optional<std::vector<double>> SpeedProblem::move_inside(std::span<const double> x,
                                                             std::string* why) const {
  return optim::move_inside(o_, x, why);
}

}  // namespace pw::optim
