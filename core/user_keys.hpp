// pipewalker/core/user_keys.hpp — the job's own variables as keys: `[define] motor = 1.0` makes
// the key "define.motor", which a sweep axis, a point list, an optimisation variable, --set, ...
// set like any numeric parameter. The physics never reads them; a Design carries their values
// (Design::user, one slot per name) so that a design point is one value, and derived keys
// (expr/definitions.hpp) follow them.
//
// Slots are handed out per process on first registration of a name and never reused, so a
// ParameterSpec found here stays valid for the life of the program (find_parameter returns it
// like a table row). A job may only name the define.* keys its own [define] declares: the job
// parser checks that, not this registry.
#pragma once

#include <string>
#include <string_view>

#include "core/parameters.hpp"

namespace pw {

inline constexpr std::string_view kUserKeyPrefix = "define.";

// Whether `key` has the form "define.NAME", NAME letters, digits and '_' (not starting with a digit).
bool is_user_key(std::string_view key);

// The row of a user key, registering it on first use; nullptr (with *why) when `key` is not of
// the form above or every one of kUserKeys slots is taken.
const ParameterSpec* register_user_key(std::string_view key, std::string* why = nullptr);

// The row of a registered user key, or nullptr (find_parameter falls back to this).
const ParameterSpec* find_user_key(std::string_view key);

}  // namespace pw
