// pipewalker/sweep/design_points.cpp — point-by-point design sets; see sweep/design_points.hpp.
#include "sweep/design_points.hpp"

#include "sweep/quantile_transform.hpp"
#include "sweep/sampling.hpp"
#include "sweep/sensitivity.hpp"

namespace pw {
namespace {

const ParameterSpec* spec_of(const std::string& key) {
  const ParameterSpec* s = find_parameter(key);
  if (!s) throw InputError("unknown parameter '" + key + "'");
  return s;
}

}  // namespace

void PointSet::apply(Design& design, std::uint64_t i) const {
  const std::size_t k = keys.size();
  for (std::size_t j = 0; j < k; ++j) specs[j]->set(design, values[i * k + j]);
}

bool PointSet::varies(std::string_view key) const {
  for (const auto& k : keys)
    if (keys_overlap(k, key)) return true;
  return false;
}

Design design_at(const Design& base, const PointSet& points, std::uint64_t i) {
  Design d = base;
  points.apply(d, i);
  return d;
}

PointSet points_in_bounds(std::span<const BoundedParameter> parameters, std::vector<double> unit, int morris_levels) {
  PointSet p;
  for (const auto& b : parameters) {
    p.keys.push_back(b.key);
    p.specs.push_back(spec_of(b.key));
  }
  const std::size_t k = p.keys.size();
  p.values.resize(unit.size());
  for (std::size_t r = 0; r < unit.size() / k; ++r)
    for (std::size_t j = 0; j < k; ++j) {
      const double u = unit[r * k + j];
      p.values[r * k + j] =
          quantile_of(parameters[j], morris_levels ? morris_level(parameters[j], u, morris_levels) : u);
    }
  p.unit = std::move(unit);
  return p;
}

PointSet sweep_points(const SweepSpec& sweep, const std::string& job_path) {
  if (sweep.sampling) {
    const SamplingSpec& s = *sweep.sampling;
    return points_in_bounds(sweep.bounded, unit_points(s.method, s.n, sweep.bounded.size(), s.seed, s.scramble));
  }
  if (sweep.points) {
    PointSet p;
    p.keys = sweep.points->keys;
    for (const auto& k : p.keys) p.specs.push_back(spec_of(k));
    p.values = sweep.points->values;
    return p;
  }
  throw InputError(job_path + ": [sweep] is a grid, not a list of points");
}

PointSet sensitivity_points(const SensitivitySpec& spec) {
  const std::size_t d = spec.parameters.size();
  if (spec.method == SensitivityMethod::Sobol)
    return points_in_bounds(spec.parameters, saltelli_design(spec.n, d, spec.seed, spec.scramble));
  return points_in_bounds(spec.parameters, morris_design(spec.n, d, spec.levels, spec.seed), spec.levels);
}

PointSet uncertainty_points(const UncertaintySpec& spec) {
  return points_in_bounds(spec.parameters,
                          unit_points(spec.method, spec.n, spec.parameters.size(), spec.seed, spec.scramble));
}

}  // namespace pw
