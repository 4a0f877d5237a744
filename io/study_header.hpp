// pipewalker/io/study_header.hpp — what the groups of a sampled study (/sensitivity of
// io/sensitivity_file.hpp, /uncertainty of io/uncertainty_file.hpp) say alike about it: the
// method, the output, the sample and how much of it was used, written and read in one place.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5.hpp"

namespace pw {

// The group attributes every study carries: NAME, C++ type (the struct's member and the stored type).
#define PW_STUDY_ATTRIBUTES(X)                                                        \
  X(method, std::string)      /* enum word (io/study_spec.hpp) */                   \
  X(output, std::string)      /* the output analysed: a field or an expression */   \
  X(scramble, std::string)    /* Sobol scrambling, enum word */                     \
  X(n, std::uint64_t)         /* base sample size (the job's n) */                  \
  X(seed, std::uint64_t)      /* the sample's seed */                               \
  X(evaluations, std::uint64_t) /* designs evaluated */                             \
  X(used, std::uint64_t)      /* designs the estimates use */                       \
  X(confidence, double)       /* level of the confidence intervals */

struct StudyHeader {
#define PW_X(name, type) type name{};
  PW_STUDY_ATTRIBUTES(PW_X)
#undef PW_X
  std::string output_units;                // the output's unit (job/study_output.hpp)
  std::vector<std::string> distributions;  // (parameter) as the job writes them: "{ lower = A, upper = B }", ...
  std::vector<std::string> notes;          // what limits the estimates (e.g. an output at the level of rounding)
  std::vector<double> y;                   // (design) the analysed output of every design, in design order
};

// The attributes above, `output_units`, `distributions` and `notes` (newline-separated) on
// `group`; and, when `y` is given, the dataset `y` over the file's `design` coordinate (NaN where
// a *_feasible output has no value), so that an expression output can be looked at per design.
void write_study_header(hid_t group, const StudyHeader& h);
// Reads them back (absent ones stay empty or 0).
void read_study_header(hid_t group, StudyHeader& h);

}  // namespace pw
