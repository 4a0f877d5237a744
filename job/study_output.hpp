// pipewalker/job/study_output.hpp — what a sampled study analyses of each design: the names a
// job's [sensitivity] and [uncertainty] `output` takes. Each design's value of it is computed
// from its results by sweep/study_output.hpp (the one place, where an expression over outputs
// and keys would plug in).
#pragma once

#include <string>
#include <string_view>

namespace pw {

// X(NAME, UNITS, TEXT): every output a study can analyse, in listing order.
// clang-format off
#define PW_STUDY_OUTPUTS(X)                                                                                  \
  X("V_exact", "m/s", "V_exact, the exact first speed at which a drive limit breaks (designs that cannot "   \
    "walk count 0); needs solver.mode = \"exact\"")                                                          \
  X("V", "m/s", "V, V_exact rounded down to a multiple of solver.dv (designs that cannot walk count 0): "    \
    "where V_exact varies by less than a few dv, as near an optimum, V takes only a few values")            \
  X("V_feasible", "m/s", "V of the designs that walk; the others are left out")                             \
  X("V_exact_feasible", "m/s", "V_exact of the designs that walk; the others are left out")                 \
  X("feasible", "1", "1 for a design that walks (feasible or capped, V > 0), 0 otherwise")
// clang-format on

// Whether `name` is one of PW_STUDY_OUTPUTS.
bool is_study_output(std::string_view name);
// "\"V_exact\", \"V\", ..." for messages and the key listing.
std::string study_output_list();
// The output's units ("m/s", "1") and its TEXT, for a name of PW_STUDY_OUTPUTS ("1", "" otherwise).
std::string_view study_output_units(std::string_view name);
std::string_view study_output_text(std::string_view name);

}  // namespace pw
