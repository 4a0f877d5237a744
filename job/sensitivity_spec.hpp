// pipewalker/job/sensitivity_spec.hpp — [sensitivity]: which parameters matter, and how much.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/words.hpp"
#include "job/sweep_spec.hpp"

namespace pw {

enum class SensitivityMethod { Sobol, Morris };
PW_ENUM_WORDS(SensitivityMethod, "sobol", "morris");

struct SensitivitySpec {
  bool present = false;
  SensitivityMethod method = SensitivityMethod::Sobol;
  std::uint64_t n = 1024;    // sobol: base samples N (N (d + 2) evaluations); morris: trajectories r (r (d + 1))
  std::uint64_t seed = 0;
  int bootstrap = 1000;      // resamples for the confidence intervals (0: none)
  double confidence = 0.95;  // level of the intervals
  int levels = 4;            // morris: grid levels p (even, >= 2)
  SobolScramble scramble = SobolScramble::Shift;
  std::string output = "V";  // what is analysed: a name of job/study_output.hpp
  std::vector<BoundedParameter> parameters;
};

}  // namespace pw
