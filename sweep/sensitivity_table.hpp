// pipewalker/sweep/sensitivity_table.hpp — a sensitivity study's result as the /sensitivity
// group's table (io/sensitivity_file.hpp) and back: the one place the study meets the file.
#pragma once

#include "io/sensitivity_file.hpp"
#include "sweep/sensitivity_study.hpp"

namespace pw {

// The result as the /sensitivity group's table.
SensitivityTable to_table(const SensitivitySpec& spec, const SensitivityResult& r);
// And back, for a finished file (`--resume` of a complete run prints its indices).
SensitivityResult from_table(const SensitivityTable& t);

}  // namespace pw
