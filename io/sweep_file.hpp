// pipewalker/io/sweep_file.hpp — a sweep's HDF5 files: the final file (layout in HDF5_LAYOUT.md),
// the per-chunk files of a run in progress, and shard files.
//
// Results travel as columns over a range of consecutive linear grid indices. The final file's
// datasets are written range by range as hyperslabs, so memory stays bounded by one range.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <H5Cpp.h>

#include "core/step.hpp"
#include "io/job.hpp"

namespace pw {

// Per-design results of a range of designs.
struct SweepColumns {
  std::vector<double> V, V_exact, binding_phase;
  std::vector<std::uint8_t> feasible;
  std::vector<std::int8_t> status, binding_leg, binding_joint, binding_condition;
  void resize(std::size_t n);
  std::size_t size() const { return V.size(); }
};

// Steps of several designs, stacked in design order (the /trajectories group).
struct StackedSteps {
  int n_samples = 0;                  // rows per step (samples + 1)
  std::vector<std::uint64_t> design;  // linear grid index of each step
  std::vector<double> speed;          // V of each
  std::vector<double> t, q, qdot, qddot, torque, foot, reaction;
  std::vector<std::uint8_t> supporting;
  std::size_t count() const { return design.size(); }
  void append(std::uint64_t linear, const StepTrajectory& step);
  void append(const StackedSteps& other, std::size_t i);  // step i of other
  void clear();
};

// An axis as written into a file.
struct AxisColumn {
  std::string key;
  std::vector<double> values;
};

// What every sweep-type file (final, chunk, shard) records about its job and grid.
struct SweepMeta {
  std::uint64_t fingerprint = 0;
  std::uint64_t n_designs = 0, chunk_size = 0, n_chunks = 0;
  std::vector<AxisColumn> axes;
  std::string mode;          // "exact" / "scan"
  std::string trajectories;  // "none" / "best" / "all"
};

std::string fingerprint_hex(std::uint64_t fingerprint);  // 16 hex digits

// ---- chunk files (in OUT.h5.chunks/) -----------------------------------------------------
struct ChunkHeader {
  std::uint64_t fingerprint = 0;
  std::uint64_t chunk = 0, begin = 0, end = 0;
  std::uint64_t n_steps = 0;      // trajectories stored
  double compute_seconds = 0.0;
};

// Writes atomically (PATH.tmp, fsync, rename, fsync of the directory).
void write_chunk_file(const std::string& path, const ChunkHeader& header, const SweepColumns& columns,
                      const StackedSteps* steps);
// The header, or nullopt if the file is not a complete chunk file.
std::optional<ChunkHeader> read_chunk_header(const std::string& path);
void read_chunk_file(const std::string& path, SweepColumns& columns, StackedSteps* steps);

// ---- the final sweep file ------------------------------------------------------------------
struct SweepTiming {
  int threads = 1;
  double run_seconds = 0, compute_seconds = 0, write_seconds = 0, designs_per_second = 0;
};

class SweepFileWriter {
 public:
  // Writes into a new `file` (see write_file_atomically) the common attributes, the axis
  // coordinates and the per-design datasets, unwritten.
  SweepFileWriter(H5::H5File& file, const Job& job, const SweepMeta& meta);
  ~SweepFileWriter();
  SweepFileWriter(const SweepFileWriter&) = delete;
  SweepFileWriter& operator=(const SweepFileWriter&) = delete;

  // Writes the designs [begin, begin + columns.size()).
  void write(std::uint64_t begin, const SweepColumns& columns);
  // Creates /trajectories for `count` steps of `n_samples` rows. With `design_of` (linear grid
  // index -> the design evaluated there, i.e. design_at(base, grid, index)), also the per-design
  // parameter values `design_values` and derived values `derived_values`.
  void begin_steps(std::uint64_t count, int n_samples, std::function<Design(std::uint64_t)> design_of = {});
  // Appends steps (in order) to /trajectories.
  void write_steps(const StackedSteps& steps);
  void finish(const SweepTiming& timing);  // timing attributes, close

 private:
  struct Impl;
  Impl* impl_;
};

// ---- shard files ---------------------------------------------------------------------------
// A shard file holds the results of a subset of chunks, flat over their designs: coordinate
// `design` (linear index) and `chunk` (chunk indices held), and the per-design datasets.
struct ShardInfo {
  SweepMeta meta;
  int shard_index = 0, shard_count = 0;  // K of N, 1-based
  std::vector<std::uint64_t> chunks;     // held, ascending
  std::vector<double> chunk_compute_seconds;
  std::uint64_t n_rows = 0;              // designs held
  int threads = 1;
  std::string job_text, job_path, job_overrides;
};

class ShardFileWriter {
 public:
  ShardFileWriter(H5::H5File& file, const Job& job, const SweepMeta& meta, int shard_index,
                  int shard_count, const std::vector<std::uint64_t>& chunks, std::uint64_t n_rows,
                  std::uint64_t n_steps, int n_samples);
  ~ShardFileWriter();
  ShardFileWriter(const ShardFileWriter&) = delete;
  ShardFileWriter& operator=(const ShardFileWriter&) = delete;
  // Appends one chunk's rows (chunks in the order given to the constructor).
  void write_chunk(std::uint64_t begin, const SweepColumns& columns, const StackedSteps* steps,
                   double compute_seconds);
  void finish(const SweepTiming& timing);

 private:
  struct Impl;
  Impl* impl_;
};

// Reads a shard file's description; throws InputError if it is not a complete shard file.
ShardInfo read_shard_info(const std::string& path);

class ShardReader {
 public:
  explicit ShardReader(const std::string& path);
  ~ShardReader();
  ShardReader(const ShardReader&) = delete;
  ShardReader& operator=(const ShardReader&) = delete;
  const ShardInfo& info() const;
  // Rows [row, row + n) into columns (resized to n).
  void read_rows(std::uint64_t row, std::uint64_t n, SweepColumns& columns);
  // Appends the stored steps of designs in [design_begin, design_end).
  void read_steps(std::uint64_t design_begin, std::uint64_t design_end, StackedSteps& steps);
  std::uint64_t count_steps(std::uint64_t design_begin, std::uint64_t design_end);

 private:
  struct Impl;
  Impl* impl_;
};

// ---- reading a final sweep file (report) -----------------------------------------------------
struct SweepFileContents {
  std::string kind;
  std::vector<AxisColumn> axes;
  std::vector<double> V;
  std::vector<std::int8_t> status;
};
SweepFileContents read_sweep_file(const std::string& path);

// Root string attribute of any file, or nullopt.
std::optional<std::string> read_root_string_attribute(const std::string& path, const std::string& name);

}  // namespace pw
