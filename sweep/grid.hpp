// pipewalker/sweep/grid.hpp — a sweep's grid of designs, and its cut into chunks.
//
// The grid is the Cartesian product of the job's axes in job order, last axis fastest (C order):
// a design's linear index is its C-order index. Chunks are fixed runs of consecutive linear
// indices; their size is a pure function of the job, so every run, resume and shard agrees.
#pragma once

#include <atomic>
#include <cstdint>
#include <stdexcept>
#include <span>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/parameters.hpp"
#include "job/job.hpp"

namespace pw {

struct GridAxis {
  std::string key;                   // parameter key, e.g. "gait.x2[2]"
  const ParameterSpec* spec = nullptr;
  std::vector<double> values;
};

// Preparing the grid was stopped by the stop flag.
struct PreparationStopped : std::runtime_error {
  PreparationStopped() : std::runtime_error("stopped while preparing the grid") {}
};

class SweepGrid {
 public:
  // Validates the axes (known keys, values present and allowed, no key or array element twice,
  // no value twice: O(n log n)). Throws InputError; with `stop` set (SIGINT/SIGTERM) while a
  // long axis is checked, throws PreparationStopped within a fraction of a second.
  explicit SweepGrid(const SweepSpec& spec, const std::atomic<bool>* stop = nullptr);

  // The grid's dimensions; with [sweep] zip the last is `zip` (spec nullptr, values 0..m-1).
  const std::vector<GridAxis>& axes() const { return axes_; }
  // The zipped axes (entry k of the `zip` dimension sets value k of each); empty without zip.
  const std::vector<GridAxis>& zipped() const { return zip_; }
  std::size_t rank() const { return axes_.size(); }
  const std::vector<std::uint64_t>& shape() const { return shape_; }
  std::uint64_t size() const { return size_; }

  // Multi-index (one entry per axis) of a linear index, and back.
  void unravel(std::uint64_t linear, std::span<std::uint64_t> index) const;
  std::vector<std::uint64_t> unravel(std::uint64_t linear) const;
  std::uint64_t ravel(std::span<const std::uint64_t> index) const;

  // Sets every axis's parameter of `design` to its value at `linear`, in axis order.
  void apply(Design& design, std::uint64_t linear) const;

  // True when `key` is an axis, or an element/whole array overlapping one.
  bool sweeps(std::string_view key) const;

 private:
  std::vector<GridAxis> axes_;
  std::vector<GridAxis> zip_;
  std::vector<std::uint64_t> shape_;
  std::vector<std::uint64_t> strides_;
  std::uint64_t size_ = 1;
};

// The base design with the grid point `linear` applied. Derived values (h, a2, I2, Delta)
// follow when make_model resolves the result.
Design design_at(const Design& base, const SweepGrid& grid, std::uint64_t linear);

// The grid cut into chunks [begin(c), end(c)).
struct ChunkPlan {
  std::uint64_t n_designs = 0;
  std::uint64_t chunk_size = 1;
  std::uint64_t n_chunks = 0;
  std::uint64_t begin(std::uint64_t c) const { return c * chunk_size; }
  std::uint64_t end(std::uint64_t c) const {
    std::uint64_t e = (c + 1) * chunk_size;
    return e < n_designs ? e : n_designs;
  }
  std::uint64_t chunk_of(std::uint64_t linear) const { return linear / chunk_size; }
};

// Chunk size from the grid size (~16 chunks for small grids, so shards and resume have several)
// and the cost of a design: at most about 2^20 samples a chunk (8192 designs of 100 samples,
// 32768 of 20; 4096 to 65536), so each chunk file's fixed cost stays small against its compute
// time; and the trajectory output (smaller chunks for "all", which keeps
// every step of a chunk in memory until the chunk is written); with k scenarios, at most 2^22 / k
// designs (at least 1: a chunk's k V_exact per design within 32 MiB).
ChunkPlan plan_chunks(std::uint64_t n_designs, TrajectoryOutput trajectories, int samples, std::uint64_t scenarios = 1);

}  // namespace pw
