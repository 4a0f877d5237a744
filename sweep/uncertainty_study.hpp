// pipewalker/sweep/uncertainty_study.hpp — an [uncertainty] study of the robot: the analysed
// output of every design (sweep/study_output.hpp) and whether it walks, turned into the
// propagation estimates (sweep/uncertainty.hpp), which inputs the designs that cannot walk have
// in common, notes, and the report `pipewalker uncertainty` prints.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "job/uncertainty_spec.hpp"
#include "sweep/design_points.hpp"
#include "sweep/uncertainty.hpp"

namespace pw {

struct UncertaintyResult {
  std::string output = "V_exact";  // the analysed output (job/study_output.hpp)
  std::vector<BoundedParameter> parameters;
  SamplingMethod method = SamplingMethod::Sobol;
  SobolScramble scramble = SobolScramble::Shift;
  std::uint64_t n = 0, seed = 0;
  double confidence = 0.95;
  Propagation estimates;             // event: the design walks
  std::vector<InputShift> failing;   // the inputs of the designs that cannot walk, most different first
  std::vector<std::string> notes;
  // The failing inputs whose difference is real (ks above its critical distance).
  std::vector<InputShift> telling() const;
};

// From the designs' analysed outputs y (n, NaN: no value) and whether each walks (in the order
// of uncertainty_points(spec)); `rounding` as analyse_sensitivity's. Throws InputError when no
// design has a value of the output.
UncertaintyResult analyse_uncertainty(const UncertaintySpec& spec, const PointSet& points, const std::vector<double>& y,
                                      const std::vector<std::uint8_t>& walk, double rounding);

// The report: P(walks), mean, sd, each quantile and exceedance with its interval, then which
// inputs the designs that cannot walk have in common, and the notes.
std::string uncertainty_report(const UncertaintyResult& r);

}  // namespace pw
