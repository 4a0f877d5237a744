// pipewalker/sweep/design_points.hpp — a list of designs given point by point: the sampled
// sweeps (Sobol / LHS / random within bounds), point lists (CSV or inline) and the designs of a
// sensitivity study (Saltelli's or Morris's). Design i sets each key to values(i, k) — the exact
// double it is evaluated with and stored as — on top of the job's base design.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/parameters.hpp"
#include "job/job.hpp"

namespace pw {

struct PointSet {
  std::vector<std::string> keys;             // (k) varied parameter keys, in job order
  std::vector<const ParameterSpec*> specs;   // (k)
  std::vector<double> values;                // (n, k) row-major
  std::vector<double> unit;                  // (n, k) the unit-cube points behind a sampled set; empty for lists

  std::uint64_t size() const { return keys.empty() ? 0 : values.size() / keys.size(); }
  std::size_t rank() const { return keys.size(); }
  double value(std::uint64_t i, std::size_t k) const { return values[i * keys.size() + k]; }
  // Sets every key of design i, in key order.
  void apply(Design& design, std::uint64_t i) const;
  // Whether `key` is varied (also an array element / whole array overlapping a varied key).
  bool varies(std::string_view key) const;
};

// The base design with point i applied.
Design design_at(const Design& base, const PointSet& points, std::uint64_t i);

// From keys and unit-cube points (n, k): values = each parameter's quantile of u (its
// distribution's, sweep/quantile_transform.hpp; uniform: lower + u (upper - lower)). With
// `morris_levels` p > 0 the points are a Morris grid: a parameter that is not uniform takes the
// quantiles of the centres of p equal-probability strata (morris_level).
PointSet points_in_bounds(std::span<const BoundedParameter> parameters, std::vector<double> unit, int morris_levels = 0);

// A sweep's sampled set (sampling + bounded axes) or point list. Throws InputError when the
// sweep is a grid.
PointSet sweep_points(const SweepSpec& sweep, const std::string& job_path);

// The designs of a [sensitivity] study: Saltelli's n (d + 2) rows (method sobol) or Morris's
// r (d + 1) rows (method morris), in the unit cube and mapped onto the parameters' bounds.
PointSet sensitivity_points(const SensitivitySpec& spec);

// The designs of an [uncertainty] study: n points (Sobol / LHS / random) on the parameters'
// distributions.
PointSet uncertainty_points(const UncertaintySpec& spec);

}  // namespace pw
