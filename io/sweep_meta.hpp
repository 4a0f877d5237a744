// pipewalker/io/sweep_meta.hpp — what every sweep file (final, chunk, shard) records about its
// job and design set (SweepMeta), which part of the sweep it holds (SweepPart), its timing, the
// damaged-file error every reader throws, and the layout of the final file's /trajectories.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/encoded_steps.hpp"
#include "io/hdf5.hpp"
#include "io/job.hpp"
#include "io/stacked_chunks.hpp"
#include "io/sweep_fields.hpp"

namespace pw {

// A file that is not what it claims to be: unreadable, failed checksum, values outside their
// domain, inconsistent structure. The message names the file and what is wrong.
class DamagedFile : public InputError {
 public:
  DamagedFile(const std::string& path, const std::string& why);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// A coordinate of the per-design datasets: one per dimension of the design set (a grid: its
// axes, in order, the last varying fastest).
struct AxisColumn {
  std::string key;
  std::vector<double> values;
  // An index coordinate of a generated set (sweep/sampled_set.hpp) holds no values: 0 .. length-1.
  std::uint64_t length = 0;
  std::uint64_t size() const { return values.empty() ? length : values.size(); }
};

// Coordinates named `design` or `zip` are index coordinates (0..n-1, written as int64): `design`
// is the one dimension of a sampled set or point list, `zip` the grid dimension of zipped axes.
bool is_index_coordinate(std::string_view key);

// A variable over one index coordinate: each varied key of a sampled set / point list over
// `design`, each zipped key over `zip`; the exact doubles the designs were evaluated with.
struct CoordinateVariable {
  std::string key;             // parameter key, e.g. "gait.s"
  std::string over;            // "design" or "zip"
  std::vector<double> values;  // one per entry of `over`
  // A generated set's variable (sweep/sampled_set.hpp) holds no values: `length` entries, which
  // fill(begin, out) writes, entries begin .. begin + out.size() - 1, block by block.
  std::uint64_t length = 0;
  std::function<void(std::uint64_t begin, std::span<double> out)> fill = nullptr;
  std::uint64_t size() const { return fill ? length : values.size(); }
};

// What every sweep file (final, partial) records about its job and design set.
struct SweepMeta {
  std::uint64_t fingerprint = 0;
  std::string resolved;  // the job's resolved text behind `fingerprint` (io/fingerprint.hpp); written, not read
  std::uint64_t n_designs = 0, chunk_size = 0, n_chunks = 0;
  std::vector<AxisColumn> axes;  // the coordinates; product of their lengths = n_designs
  std::string mode;              // "exact" / "scan"
  std::string trajectories;      // "none" / "best" / "all"
  int best = 0;                  // K of "best"
  int n_samples = 0;             // rows of a stored step (solver.samples + 1)
  double v_max = 0.0;            // largest solver.v_max of any design: bound for V, V_exact
  TrajectoryPrecision precision = TrajectoryPrecision::Float64;      // of stored step arrays
  TrajectoryCompression compression = TrajectoryCompression::Gzip;  // of the final /trajectories
  // The builds that computed the designs (core/build_info.hpp): the distinct values, ", "-joined
  // (a merge of shards of different builds, "x86-64 sse2, x86-64 avx2 fma"); empty: this build.
  std::string instruction_set;
  // [scenarios] (sweep/scenarios.hpp): how many (0: none; every file), and each scenario key's
  // value per scenario over `scenario` (final files only; partial files rebuild them from the job).
  std::uint64_t n_scenarios = 0;
  std::vector<CoordinateVariable> scenario_variables;
  // Beyond the grid (final files only; partial files rebuild them from the job):
  std::vector<CoordinateVariable> variables;
  std::vector<std::pair<std::string, std::string>> attributes;  // extra root attributes (design_set, ...)
};

// ---- the final file's /trajectories: HDF5 chunks of many designs, written directly -----------
//
// Every array of a final file's /trajectories is chunked over whole designs (io/stacked_chunks.hpp:
// trajectory_chunk_rows designs per chunk for the step arrays, 4096 for the per-design ones) and
// its chunks are encoded outside HDF5 (shuffle, deflate or LZ4, Fletcher32) and stored with
// H5Dwrite_chunk. The arrays, in the order of trajectory_arrays (io/encoded_steps.hpp):
std::vector<StackedArray> final_trajectory_arrays(const SweepMeta& meta);
// Their pipeline: shuffle, deflate level 1 (libdeflate) or LZ4, Fletcher32.
ChunkCodec final_trajectory_codec(const SweepMeta& meta);
// The rows of `steps` (stored rows first_row.. of the file) in that order; grid_index is computed
// into `grid_index` (kept alive by the caller with `steps`).
StackedRows trajectory_rows(const StackedSteps& steps, std::uint64_t first_row, const SweepMeta& meta,
                            std::vector<std::int64_t>& grid_index);
// Runs `tasks` encode tasks (task index, the thread's scratch); the sweep passes one on its TBB
// arena. The default runs them in turn.
using EncodeRunner = std::function<void(std::size_t tasks, const std::function<void(std::size_t, ChunkScratch&)>& task)>;
EncodeRunner serial_encode_runner();

std::string fingerprint_hex(std::uint64_t fingerprint);  // 16 hex digits

// Which part of a sweep a file holds: the whole sweep, or shard K of N (1-based).
struct SweepPart {
  int shard_index = 0, shard_count = 0;  // 0/0: whole
  bool whole() const { return shard_count == 0; }
  std::string text() const;  // "whole" or "K/N"
  static std::optional<SweepPart> parse(const std::string& text);
  bool operator==(const SweepPart&) const = default;
};

struct SweepTiming {
  int threads = 1;
  double run_seconds = 0, compute_seconds = 0, write_seconds = 0, designs_per_second = 0;
};

}  // namespace pw
