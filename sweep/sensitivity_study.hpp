// pipewalker/sweep/sensitivity_study.hpp — a [sensitivity] study of the robot: which output the
// indices are of (from each design's status and V), the indices, and their ranked table.
// The maths is sweep/sensitivity.hpp's; this file only turns sweep results into its inputs.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "job/sensitivity_spec.hpp"
#include "sweep/design_points.hpp"
#include "sweep/sensitivity.hpp"

namespace pw {

// The analysed output of one design from its status code (core SpeedStatus as stored, 0
// feasible, 1 infeasible, 2 at_rest, 3 capped) and V:
//   V          V of a walking design (feasible, capped), 0 for one that cannot walk
//              (infeasible, at rest): a design that cannot walk has no speed;
//   V_feasible V of walking designs, NaN (left out of the estimators) otherwise;
//   feasible   1 for a walking design, 0 otherwise (indices of the probability to walk).
double study_output(SensitivityOutput output, std::int8_t status, double V);
bool walks(std::int8_t status, double V);

struct SensitivityResult {
  SensitivityMethod method = SensitivityMethod::Sobol;
  SensitivityOutput output = SensitivityOutput::V;
  std::vector<BoundedParameter> parameters;
  SobolIndices sobol;     // method sobol
  MorrisIndices morris;   // method morris
  std::uint64_t evaluations = 0;
  double feasible_fraction = 0;  // share of walking designs among all evaluated
  std::vector<double> y;         // (evaluations) the analysed output of each design
  // Parameter order by importance: ST (sobol) or mu* (morris), largest first, NaN last.
  std::vector<std::size_t> ranking() const;
};

// Indices from the designs' statuses and V (in the order of sensitivity_points(spec)). Throws
// InputError when the output has no variance (e.g. no design walks) or too few usable values.
SensitivityResult analyse_sensitivity(const SensitivitySpec& spec, const PointSet& points,
                                      std::span<const std::int8_t> status, std::span<const double> V);

// The ranked table: "parameter  S1  S1 conf  ST  ST conf" (morris: mu*, mu* conf, mu, sigma).
std::string sensitivity_table(const SensitivityResult& r);

}  // namespace pw
