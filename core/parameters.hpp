// pipewalker/core/parameters.hpp — the table of every numeric design parameter, by job-file key.
//
// One row per scalar a job file, `--set`, a sweep axis or an optimisation variable can name:
// "robot.l2", "gait.x2[2]", "drives.knee.max_speed", ... Array keys ("gait.x2", "gait.gamma")
// have one row per element ("gait.x2[0]" .. "gait.x2[3]", pairs (1,2) .. (7,8)) and one row for
// the whole array, whose setter sets all four. The table knows units, a description and what
// values are allowed; it reads and writes a Design. It does no I/O: parsing lives in io/.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/design.hpp"

namespace pw {

enum class ValueRule {
  Finite,          // any finite number
  Positive,        // finite and > 0
  NonNegative,     // finite and >= 0
  Sign,            // exactly +1 or -1 (knee branch gamma)
  PositiveInteger, // a whole number in [1, 10^7]
  OpenUnitQuarter, // 0 <= x < 1/4 (tau1: the swing must have time to move)
};

struct ParameterSpec {
  std::string_view key;          // job-file key, e.g. "robot.l2", "gait.x2[1]", "gait.x2"
  std::string_view unit;         // SI unit, "1" for dimensionless
  std::string_view description;  // one line, for HDF5 attributes and --help
  ValueRule rule;
  double (*get)(const Design&);  // for a whole-array key: element 0
  void (*set)(Design&, double);  // for a whole-array key: every element
};

// All parameters, in job-file order.
std::span<const ParameterSpec> parameter_table();

// The row for `key`, or nullptr. Accepts "gait.x2" and "gait.x2[k]" for k = 0..3.
const ParameterSpec* find_parameter(std::string_view key);

// Keys of one parameter: an array element "gait.x2[2]" names part of "gait.x2", so the two
// overlap (a job may not vary both), while "gait.x2[1]" and "gait.x2[2]" do not. The one rule.
constexpr std::string_view base_key(std::string_view key) { return key.substr(0, key.find('[')); }
constexpr bool keys_overlap(std::string_view a, std::string_view b) {
  if (a == b) return true;
  const bool ia = a.find('[') != std::string_view::npos, ib = b.find('[') != std::string_view::npos;
  return base_key(a) == base_key(b) && (!ia || !ib);
}

// No parameter may exceed this magnitude: the solver squares products of parameters, and
// beyond it they would overflow double (check_value refuses such values, naming the key).
inline constexpr double kMaxParameterMagnitude = 1e100;

// Why `value` is not allowed for `spec` ("must be > 0", ...), or nullopt when it is allowed.
std::optional<std::string> check_value(const ParameterSpec& spec, double value);

// Words for a rule, e.g. "a positive number", for error messages.
std::string_view describe_rule(ValueRule rule);

}  // namespace pw
