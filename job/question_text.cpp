// pipewalker/job/question_text.cpp — see job/question_text.hpp.
#include "job/question_text.hpp"

#include <cmath>

#include "core/user_keys.hpp"

namespace pw {

namespace rule {
std::string describe(Define) {
  return "a table { NAME = number, KEY = \"expression\", ... }";
}
std::string describe(Expr) { return "a string: an output name or an expression (muParser syntax, full key names)"; }
std::string describe(Constraints) {
  return "an array of { expr = E, min = A, max = B } (min, max or both)";
}
std::string describe(Objectives) {
  return "an array of 2 or 3 { expr = E, sense = \"maximize\" | \"minimize\" }";
}
std::string describe(Reals) { return "an array of numbers, one per objective"; }
}  // namespace rule

namespace {
using toml_text::number;
using toml_text::quoted;

std::string define_name(const std::string& key) {
  return key.starts_with(kUserKeyPrefix) ? key.substr(kUserKeyPrefix.size()) : key;
}
}  // namespace

OptText value_text(const DefineSpec& d, rule::Define, TextMode) {
  if (!d.present()) return std::nullopt;
  std::string s = "{";
  bool first = true;
  for (std::size_t i = 0; i < d.variables.size(); ++i, first = false)
    s += std::string(first ? " " : ", ") + toml_text::key(define_name(d.variables[i])) + " = " + number(d.values[i]);
  for (const auto& def : d.derived) {
    s += std::string(first ? " " : ", ") + toml_text::key(define_name(def.key)) + " = " + quoted(def.expression);
    first = false;
  }
  return s + " }";
}

OptText value_text(const GoalObjective& o, rule::Expr, TextMode) { return quoted(o.expr); }

OptText value_text(const std::vector<GoalConstraint>& c, rule::Constraints, TextMode) {
  if (c.empty()) return std::nullopt;
  std::string s = "[";
  for (std::size_t i = 0; i < c.size(); ++i) {
    s += std::string(i ? ", " : " ") + "{ expr = " + quoted(c[i].expr);
    if (!std::isnan(c[i].min)) s += ", min = " + number(c[i].min);
    if (!std::isnan(c[i].max)) s += ", max = " + number(c[i].max);
    s += " }";
  }
  return s + " ]";
}

OptText value_text(const ParetoSpec& p, rule::Objectives, TextMode) {
  if (p.objectives.empty()) return std::nullopt;
  std::string s = "[";
  for (std::size_t i = 0; i < p.objectives.size(); ++i)
    s += std::string(i ? ", " : " ") + "{ expr = " + quoted(p.objectives[i].expr) + ", sense = " +
         quoted(word(p.objectives[i].sense)) + " }";
  return s + " ]";
}

OptText value_text(const ParetoSpec& p, rule::Reals, TextMode) {
  if (p.reference.empty()) return std::nullopt;
  std::string s = "[";
  for (std::size_t i = 0; i < p.reference.size(); ++i) s += (i ? ", " : "") + number(p.reference[i]);
  return s + "]";
}

}  // namespace pw
