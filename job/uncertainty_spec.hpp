// pipewalker/job/uncertainty_spec.hpp — [uncertainty]: how sure is V? The design's uncertain
// inputs (tolerances, masses, friction, ...) as distributions, propagated by a sampled set of
// designs: the probability to walk, the output's mean, sd and quantiles, and the probability
// that it reaches each threshold, each with its interval.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "job/sweep_spec.hpp"

namespace pw {

struct UncertaintySpec {
  bool present = false;
  SamplingMethod method = SamplingMethod::Sobol;
  std::uint64_t n = 4096;  // designs sampled
  std::uint64_t seed = 0;
  SobolScramble scramble = SobolScramble::Shift;  // sobol only
  std::string output = "V_exact";                  // a name of job/study_output.hpp
  std::vector<double> quantiles = {0.05, 0.5, 0.95};  // levels in (0, 1), increasing
  std::vector<double> thresholds;                     // P(output >= t) for each, increasing
  double confidence = 0.95;                           // level of every interval
  std::vector<BoundedParameter> parameters;           // the uncertain inputs, with their distributions
};

}  // namespace pw
