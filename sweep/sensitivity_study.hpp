// pipewalker/sweep/sensitivity_study.hpp — a [sensitivity] study of the robot: the indices of
// the analysed output (sweep/study_output.hpp: one value per design), notes on what they can
// say, and their ranked table. The maths is sweep/sensitivity.hpp's; this file only turns sweep
// results into its inputs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "job/sensitivity_spec.hpp"
#include "sweep/design_points.hpp"
#include "sweep/sensitivity.hpp"

namespace pw {

struct SensitivityResult {
  SensitivityMethod method = SensitivityMethod::Sobol;
  std::string output = "V";       // the analysed output (job/study_output.hpp)
  std::vector<BoundedParameter> parameters;
  SobolIndices sobol;     // method sobol
  MorrisIndices morris;   // method morris
  std::uint64_t evaluations = 0;
  double feasible_fraction = 0;  // share of walking designs among all evaluated
  std::vector<double> y;         // (evaluations) the analysed output of each design
  std::vector<std::string> notes;  // what limits the indices (an output whose variance is that of rounding)
  // Parameter order by importance: ST (sobol) or mu* (morris), largest first, NaN last.
  std::vector<std::size_t> ranking() const;
};

// Indices from the designs' analysed outputs y (in the order of sensitivity_points(spec); NaN
// left out) of which `walking` walk. `rounding`: the step a rounded output (V) is a multiple of
// (solver.dv), 0 for an exact one; when the output's variance is mostly that of rounding (its sd
// below 1.3 steps: rounding's variance step^2/12 over 5 % of it) a note says so and names
// V_exact. Throws InputError when the output has no variance (e.g. no design walks), varies only
// at the level of floating-point rounding, or has too few usable values.
SensitivityResult analyse_sensitivity(const SensitivitySpec& spec, const PointSet& points, std::vector<double> y,
                                      std::uint64_t walking, double rounding);

// The ranked table: "parameter  S1  S1 conf  ST  ST conf" (morris: mu*, mu* conf, mu, sigma).
std::string sensitivity_table(const SensitivityResult& r);

}  // namespace pw
