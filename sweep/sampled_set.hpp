// pipewalker/sweep/sampled_set.hpp — a [sweep] sampled set (Sobol / LHS / random points on the
// axes' distributions) whose points are generated for the range a chunk asks, never held whole:
// memory O(chunk) at any n up to kMaxSampledPoints.
//
// Design i is the same double for double as the whole set (sweep/sampling.hpp's unit_points,
// then quantile_of per axis) would give it: point i is a pure function of (method, n, d, seed,
// scramble, i) (sweep/sampling.hpp: unit_points_block). The file's `design` coordinate and its
// varied keys (coordinate variables over `design`) are written block by block from the same
// generator (io/sweep_meta.hpp: AxisColumn::length, CoordinateVariable::fill).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/parameters.hpp"
#include "sweep/design_set.hpp"

namespace pw {

// What generates the values of a sampled set: the axes and the sampling; shared by the set and
// the coordinate variables it hands out (which may outlive it in a SweepMeta copy).
struct SampledPoints {
  std::vector<BoundedParameter> parameters;  // (k) in job order
  std::vector<const ParameterSpec*> specs;   // (k)
  SamplingSpec sampling;

  std::size_t rank() const { return parameters.size(); }
  // Rows begin .. begin+count of the values, row-major shape (count, k): the exact doubles
  // design begin+r is evaluated with and stored as.
  std::vector<double> values(std::uint64_t begin, std::uint64_t count) const;
};

class SampledDesignSet final : public DesignSet {
 public:
  SampledDesignSet(const Design& base, std::vector<BoundedParameter> parameters, const SamplingSpec& sampling,
                   std::vector<std::pair<std::string, std::string>> attributes, DefineSpec define = {});
  std::uint64_t count() const override { return points_->sampling.n; }
  Design design_at(std::uint64_t index) const override;
  // Generates the range's points once (one Sobol seek per range, not per design).
  DesignsIn designs_in(std::uint64_t begin, std::uint64_t end) const override;
  std::vector<AxisColumn> coordinates() const override;
  // The base's, or the largest sampled solver.v_max (a streamed pass over the set, O(1) memory).
  double v_max() const override;
  bool varies(std::string_view key) const override;
  std::vector<CoordinateVariable> variables() const override;
  std::vector<std::pair<std::string, std::string>> attributes() const override { return attributes_; }
  const SampledPoints& points() const { return *points_; }

 private:
  Design base_;
  std::shared_ptr<const SampledPoints> points_;
  std::vector<std::pair<std::string, std::string>> attributes_;
  DefineSpec define_;  // [define]'s derived keys, applied to every design (checked before the run)
};

}  // namespace pw
