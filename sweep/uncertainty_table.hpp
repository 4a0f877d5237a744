// pipewalker/sweep/uncertainty_table.hpp — an uncertainty study's result as the /uncertainty
// group's table (io/uncertainty_file.hpp) and back: the one place the study meets the file.
#pragma once

#include "io/uncertainty_file.hpp"
#include "sweep/uncertainty_study.hpp"

namespace pw {

UncertaintyTable to_table(const UncertaintyResult& r);
// And back, for a finished file (`--resume` of a complete run prints its estimates); the
// parameters' distributions are left uniform over [lower, upper]: the caller has the job's.
UncertaintyResult from_table(const UncertaintyTable& t);

}  // namespace pw
