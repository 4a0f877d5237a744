#include "sweep/design_set.hpp"

#include <algorithm>

#include "sweep/sampled_set.hpp"

namespace pw {
namespace {
std::unique_ptr<DesignSet> make_design_set_of(const Job& job, const std::atomic<bool>* stop);
}  // namespace

DesignSet::DesignsIn DesignSet::designs_in(std::uint64_t, std::uint64_t) const {
  return [this](std::uint64_t i) { return design_at(i); };
}

std::vector<AxisColumn> GridDesignSet::coordinates() const {
  std::vector<AxisColumn> c;
  for (const auto& a : grid_.axes()) c.push_back({a.key, a.values});
  return c;
}

std::vector<CoordinateVariable> GridDesignSet::variables() const {
  std::vector<CoordinateVariable> v;
  for (const auto& z : grid_.zipped()) v.push_back({z.key, "zip", z.values});
  return v;
}

double GridDesignSet::v_max() const {
  double v = base_.solver.v_max;
  for (const auto& a : grid_.axes())
    if (a.key == "solver.v_max")
      for (double x : a.values) v = std::max(v, x);
  for (const auto& z : grid_.zipped())
    if (z.key == "solver.v_max")
      for (double x : z.values) v = std::max(v, x);
  return v;
}

std::vector<AxisColumn> PointDesignSet::coordinates() const {
  std::vector<double> index(points_.size());
  for (std::uint64_t i = 0; i < points_.size(); ++i) index[i] = double(i);
  return {{"design", std::move(index)}};
}

double PointDesignSet::v_max() const {
  double v = base_.solver.v_max;
  for (std::size_t k = 0; k < points_.rank(); ++k)
    if (points_.keys[k] == "solver.v_max")
      for (std::uint64_t i = 0; i < points_.size(); ++i) v = std::max(v, points_.value(i, k));
  return v;
}

std::vector<CoordinateVariable> PointDesignSet::variables() const {
  std::vector<CoordinateVariable> out;
  const std::size_t k = points_.rank();
  for (std::size_t j = 0; j < k; ++j) {
    CoordinateVariable v{points_.keys[j], "design", std::vector<double>(points_.size())};
    for (std::uint64_t i = 0; i < points_.size(); ++i) v.values[i] = points_.value(i, j);
    out.push_back(std::move(v));
  }
  return out;
}

std::unique_ptr<DesignSet> make_design_set(const Job& job, const std::atomic<bool>* stop) {
  std::unique_ptr<DesignSet> set = make_design_set_of(job, stop);
  check_derived_values(*set, job.define, stop);
  return set;
}

namespace {
std::unique_ptr<DesignSet> make_design_set_of(const Job& job, const std::atomic<bool>* stop) {
  using Attributes = std::vector<std::pair<std::string, std::string>>;
  const SweepSpec& sw = job.sweep;
  switch (job.study) {
    case Study::Sensitivity: {
      if (!job.sensitivity.present) throw InputError(job.path + ": no [sensitivity] table");
      const SensitivitySpec& s = job.sensitivity;
      return std::make_unique<PointDesignSet>(
          job.design, sensitivity_points(s),
          Attributes{{"design_set", "sensitivity"}, {"sensitivity_method", std::string(word(s.method))}}, job.define);
    }
    case Study::Uncertainty: {
      if (!job.uncertainty.present) throw InputError(job.path + ": no [uncertainty] table");
      const UncertaintySpec& u = job.uncertainty;
      return std::make_unique<PointDesignSet>(job.design, uncertainty_points(u),
                                              Attributes{{"design_set", "uncertainty"},
                                                         {"sampling_method", std::string(word(u.method))},
                                                         {"sampling_seed", std::to_string(u.seed)},
                                                         {"sampling_scramble", std::string(word(u.scramble))}},
                                              job.define);
    }
    case Study::Sweep: break;
  }
  if (sw.sampling) {
    const SamplingSpec& s = *sw.sampling;
    return std::make_unique<SampledDesignSet>(job.design, sw.bounded, s,
                                              Attributes{{"design_set", "sampling"},
                                                       {"sampling_method", std::string(word(s.method))},
                                                       {"sampling_seed", std::to_string(s.seed)},
                                                       {"sampling_scramble", std::string(word(s.scramble))}},
                                            job.define);
  }
  if (sw.points)
    return std::make_unique<PointDesignSet>(job.design, sweep_points(sw, job.path),
                                            Attributes{{"design_set", "points"}, {"points_source", sw.points->source}}, job.define);
  if (sw.present()) return std::make_unique<GridDesignSet>(job.design, SweepGrid(sw, stop), job.define);
  std::string hint;
  if (job.sensitivity.present) hint = "; its [sensitivity] study runs with pipewalker sensitivity";
  if (job.uncertainty.present) hint += "; its [uncertainty] study runs with pipewalker uncertainty";
  throw InputError(job.path + ": no [sweep] axes: nothing to sweep (expected [sweep] axes = [{ key = ..., values = [...] }, ...], "
                   "sampling = { ... } with axes { key, lower, upper }, or points = ...)" + hint);
}
}  // namespace

}  // namespace pw
