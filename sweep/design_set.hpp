// pipewalker/sweep/design_set.hpp — the designs a sweep evaluates, as a set run_sweep iterates.
//
// A design set has a count, gives design i (the base design with its variations applied) and the
// coordinates its results are written over. The full-factorial grid of the job's axes is one
// implementation; a sampled set or a point list (one `design` coordinate, the varied keys as
// auxiliary variables) plugs in by implementing the same interface.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/design.hpp"
#include "expr/definitions.hpp"
#include "io/sweep_file.hpp"
#include "sweep/design_points.hpp"
#include "sweep/grid.hpp"

namespace pw {

class DesignSet {
 public:
  virtual ~DesignSet() = default;
  virtual std::uint64_t count() const = 0;
  // The design evaluated at `index` (0 <= index < count()).
  virtual Design design_at(std::uint64_t index) const = 0;
  // Designs begin .. end-1 (a chunk) as a function of the index: design_at by default; a set
  // that generates its points (sweep/sampled_set.hpp) generates the range's once.
  using DesignsIn = std::function<Design(std::uint64_t index)>;
  virtual DesignsIn designs_in(std::uint64_t begin, std::uint64_t end) const;
  // The coordinates of the per-design datasets, in order; their lengths multiply to count()
  // and index is the C-order index over them.
  virtual std::vector<AxisColumn> coordinates() const = 0;
  // The largest solver.v_max among the designs: the bound for V when files are verified.
  virtual double v_max() const = 0;
  // True when the set varies `key` (or an element of the array it names).
  virtual bool varies(std::string_view key) const = 0;
  // Variables over an index coordinate (`design`, `zip`): the exact values designs take.
  virtual std::vector<CoordinateVariable> variables() const { return {}; }
  // Extra root attributes describing the set (design_set, sampling_method, ...).
  virtual std::vector<std::pair<std::string, std::string>> attributes() const { return {}; }
};

// The full-factorial grid of the job's [sweep] axes over the job's design.
class GridDesignSet final : public DesignSet {
 public:
  GridDesignSet(const Design& base, SweepGrid grid, DefineSpec define = {})
      : base_(base), grid_(std::move(grid)), define_(std::move(define)) {}
  std::uint64_t count() const override { return grid_.size(); }
  Design design_at(std::uint64_t index) const override {
    Design d = pw::design_at(base_, grid_, index);
    (void)apply_definitions(define_, d);  // [define]'s derived keys; every design checked before the run
    return d;
  }
  std::vector<AxisColumn> coordinates() const override;
  double v_max() const override;
  bool varies(std::string_view key) const override { return grid_.sweeps(key); }
  std::vector<CoordinateVariable> variables() const override;
  const SweepGrid& grid() const { return grid_; }

 private:
  Design base_;
  SweepGrid grid_;
  DefineSpec define_;
};

// Designs given point by point (sweep/design_points.hpp), held whole: a point list or a
// sensitivity or uncertainty study's designs (a [sweep] sampled set: sweep/sampled_set.hpp). One coordinate `design` (0..n-1), each varied key a variable.
class PointDesignSet final : public DesignSet {
 public:
  PointDesignSet(const Design& base, PointSet points, std::vector<std::pair<std::string, std::string>> attributes,
                 DefineSpec define = {})
      : base_(base), points_(std::move(points)), attributes_(std::move(attributes)), define_(std::move(define)) {}
  std::uint64_t count() const override { return points_.size(); }
  Design design_at(std::uint64_t index) const override {
    Design d = pw::design_at(base_, points_, index);
    (void)apply_definitions(define_, d);  // [define]'s derived keys; every design checked before the run
    return d;
  }
  std::vector<AxisColumn> coordinates() const override;
  double v_max() const override;
  bool varies(std::string_view key) const override { return points_.varies(key); }
  std::vector<CoordinateVariable> variables() const override;
  std::vector<std::pair<std::string, std::string>> attributes() const override { return attributes_; }
  const PointSet& points() const { return points_; }

 private:
  Design base_;
  PointSet points_;
  std::vector<std::pair<std::string, std::string>> attributes_;
  DefineSpec define_;
};

// The design set of the job's study (job.study): for a sweep its [sweep] grid (with zip),
// sampled set or point list; for a sensitivity or uncertainty study the designs of its table.
// Throws InputError when there is none.
std::unique_ptr<DesignSet> make_design_set(const Job& job, const std::atomic<bool>* stop = nullptr);

// Refuses (InputError) a set one of whose designs takes a value [define] derives that its key does
// not allow, naming the design, the key and the definition. Nothing to do without derived keys.
void check_derived_values(const DesignSet& set, const DefineSpec& define, const std::atomic<bool>* stop = nullptr);

}  // namespace pw
