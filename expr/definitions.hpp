// pipewalker/expr/definitions.hpp — [define]'s derived keys evaluated on a design: the one hook
// every place that builds a design point calls after setting the point's values (sweep grids and
// point sets, design lists, the optimiser's and pareto's design at x, the job's own design).
#pragma once

#include <optional>
#include <string>

#include "core/design.hpp"
#include "job/define_spec.hpp"

namespace pw {

// Sets every derived key of `define` on `design`, in order, each from the values `design` holds
// then. Returns why a derived value is not allowed for its key ("drives.hip.current_torque =
// 43 * define.motor = -4.3 (job.toml:3:1): must be > 0"), leaving the rest unset; nullopt when
// all are. Compiles the expressions once per thread (muParser is not thread-safe) and reuses
// them while the definitions stay the same. No definitions: nothing to do.
std::optional<std::string> apply_definitions(const DefineSpec& define, Design& design);

// apply_definitions, throwing InputError for a value that is not allowed.
void apply_definitions_or_throw(const DefineSpec& define, Design& design);

}  // namespace pw
