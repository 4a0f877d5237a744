// pipewalker/job/define_spec.hpp — [define]: the job's own variables and keys given as
// expressions of other keys, evaluated per design after defaults, --set and the sweep's values.
//
//     [define]
//     motor = 1.0                                        # the key define.motor (a variable)
//     "drives.hip.current_torque" = "43 * define.motor"  # a key derived from others
//     "robot.a1" = "robot.l1 / 2"
//     torque = "43 * define.motor"                       # define.torque, derived
//
// A string value at a numeric key's own place ([drives.hip] current_torque = "43 * define.motor")
// is the same definition. Plain data: io/ reads it (with every check), expr/definitions.hpp
// evaluates it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pw {

// A key given as an expression of other keys.
struct Definition {
  std::string key;                // a numeric parameter key or define.NAME
  std::string expression;         // muParser syntax over full key names
  std::vector<std::string> uses;  // the keys it names, in order of first use
  std::string where;              // "FILE:LINE:COL" or "--set KEY", for messages
};

struct DefineSpec {
  std::vector<std::string> variables;       // define.NAME keys given a number, in file order
  std::vector<double> values;               // (variables) their values after --set (also in the design's slots)
  std::vector<std::string> variable_where;  // (variables) where each was given
  std::vector<Definition> derived;     // in evaluation order: each after every key it uses
  bool present() const { return !variables.empty() || !derived.empty(); }
  // The definition of `key` (or of the array `key` is an element of, or an element of it), or nullptr.
  const Definition* definition_of(std::string_view key) const;
  bool declares(std::string_view key) const;  // a variable or a derived define.NAME
};

}  // namespace pw
