// pipewalker/sweep/design_set.hpp — the designs a sweep evaluates, as a set run_sweep iterates.
//
// A design set has a count, gives design i (the base design with its variations applied) and the
// coordinates its results are written over. The full-factorial grid of the job's axes is one
// implementation; a sampled set or a point list (one `design` coordinate, the varied keys as
// auxiliary variables) plugs in by implementing the same interface.
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "core/design.hpp"
#include "io/sweep_file.hpp"
#include "sweep/grid.hpp"

namespace pw {

class DesignSet {
 public:
  virtual ~DesignSet() = default;
  virtual std::uint64_t count() const = 0;
  // The design evaluated at `index` (0 <= index < count()).
  virtual Design design_at(std::uint64_t index) const = 0;
  // The coordinates of the per-design datasets, in order; their lengths multiply to count()
  // and index is the C-order index over them.
  virtual std::vector<AxisColumn> coordinates() const = 0;
  // The largest solver.v_max among the designs: the bound for V when files are verified.
  virtual double v_max() const = 0;
  // True when the set varies `key` (or an element of the array it names).
  virtual bool varies(std::string_view key) const = 0;
};

// The full-factorial grid of the job's [sweep] axes over the job's design.
class GridDesignSet final : public DesignSet {
 public:
  GridDesignSet(const Design& base, SweepGrid grid) : base_(base), grid_(std::move(grid)) {}
  std::uint64_t count() const override { return grid_.size(); }
  Design design_at(std::uint64_t index) const override { return pw::design_at(base_, grid_, index); }
  std::vector<AxisColumn> coordinates() const override;
  double v_max() const override;
  bool varies(std::string_view key) const override { return grid_.sweeps(key); }
  const SweepGrid& grid() const { return grid_; }

 private:
  Design base_;
  SweepGrid grid_;
};

}  // namespace pw
