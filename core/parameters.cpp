#include "core/parameters.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "core/design_keys.hpp"
#include "core/user_keys.hpp"

namespace pw {
namespace {

// A field's value as a double, and a double into the field, by the field's type: a number; an
// optional number (NaN while unset: derived from others); an integer; an array (every element).
double get_field(double f) { return f; }
double get_field(int f) { return double(f); }
double get_field(const std::optional<double>& f) { return f ? *f : std::nan(""); }
template <class T, std::size_t N>
double get_field(const std::array<T, N>& a) { return double(a[0]); }
void set_field(double& f, double v) { f = v; }
void set_field(int& f, double v) { f = static_cast<int>(v); }
void set_field(std::optional<double>& f, double v) { f = v; }
template <class T, std::size_t N>
void set_field(std::array<T, N>& a, double v) {
  for (auto& e : a) set_field(e, v);
}

#define PW_PARAMETER(KEY, FIELD, UNIT, RULE, TEXT)                                                  \
  ParameterSpec{KEY, UNIT, TEXT, ValueRule::RULE, [](const Design& d) { return get_field(d.FIELD); }, \
                [](Design& d, double v) { set_field(d.FIELD, v); }},

// The design's keys (core/design_keys.hpp), with gait.lift after the foot law's keys.
// (A function's static: built on first use, whatever static initialiser asks first.)
const std::vector<ParameterSpec>& table() {
  static const std::vector<ParameterSpec> rows = [] {
  std::vector<ParameterSpec> t = {PW_DESIGN_PARAMETERS(PW_PARAMETER)};
  const auto after = std::find_if(t.begin(), t.end(), [](const ParameterSpec& p) { return p.key == "gait.gamma[3]"; });
  t.insert(after + 1, ParameterSpec{"gait.lift", "m", "swing height Delta (3.11) (default 0.5 min(h - l1, h - l2))",
                                    ValueRule::Positive,
                                    [](const Design& d) { return d.lift_rule == LiftRule::Fixed ? d.lift_value : std::nan(""); },
                                    [](Design& d, double v) {
                                      d.lift_rule = LiftRule::Fixed;
                                      d.lift_value = v;
                                    }});
  return t;
  }();
  return rows;
}

#undef PW_PARAMETER

}  // namespace

std::span<const ParameterSpec> parameter_table() { return table(); }

const ParameterSpec* find_parameter(std::string_view key) {
  for (const auto& p : table())
    if (p.key == key) return &p;
  return find_user_key(key);  // define.NAME, once a job declared it
}

std::optional<std::string> check_value(const ParameterSpec& spec, double v) {
  if (!std::isfinite(v)) return "must be a finite number";
  // Products of two such values (squared in the exact solver's quartics) must stay finite.
  if (std::abs(v) > kMaxParameterMagnitude) return "must be at most 1e100 in magnitude (larger values overflow the solver's products)";
  switch (spec.rule) {
    case ValueRule::Finite: return std::nullopt;
    case ValueRule::Positive:
      if (v <= 0.0) return "must be > 0";
      return std::nullopt;
    case ValueRule::NonNegative:
      if (v < 0.0) return "must be >= 0";
      return std::nullopt;
    case ValueRule::Sign:
      if (v != 1.0 && v != -1.0) return "must be +1 or -1";
      return std::nullopt;
    case ValueRule::PositiveInteger:
      if (v < 1.0 || v != std::floor(v) || v > 1e7) return "must be a whole number in [1, 10^7]";
      return std::nullopt;
    case ValueRule::OpenUnitQuarter:
      if (v < 0.0 || v >= 0.25) return "must be in [0, 0.25)";
      return std::nullopt;
  }
  return std::nullopt;
}

std::string_view describe_rule(ValueRule rule) {
  switch (rule) {
    case ValueRule::Finite: return "a finite number";
    case ValueRule::Positive: return "a positive number";
    case ValueRule::NonNegative: return "a non-negative number";
    case ValueRule::Sign: return "+1 or -1";
    case ValueRule::PositiveInteger: return "a whole number in [1, 10^7]";
    case ValueRule::OpenUnitQuarter: return "a number in [0, 0.25)";
  }
  return "a number";
}

}  // namespace pw
