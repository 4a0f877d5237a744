// pipewalker/io/sweep_file.hpp — a sweep's HDF5 files (layout in HDF5_LAYOUT.md): the final
// file, and the "partial sweep" files (one format for the chunk files of a run in progress and
// for shard files) it is assembled from.
//
// Writers only write: results, the steps and the values each stored design was evaluated with
// all come in with the call. Readers verify: every dataset's Fletcher32 checksum, and every
// value against its field's domain (io/sweep_fields.hpp); anything wrong is a DamagedFile.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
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
};

// What every sweep file (final, partial) records about its job and design set.
struct SweepMeta {
  std::uint64_t fingerprint = 0;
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

// ---- partial sweep files (chunk files in OUT.chunks/, shard files) ---------------------------

// A partial file holds consecutive chunks' designs flat over `design` (rows), and for
// trajectories "all" the steps of those designs, for "best" each chunk's best steps.
struct PartialInfo {
  SweepMeta meta;
  SweepPart part;                       // of the run that wrote it
  bool chunk_file = false;              // "chunk" (one chunk of a run in progress) or "shard"
  std::vector<std::uint64_t> chunks;    // held, ascending
  std::vector<double> chunk_compute_seconds;
  std::uint64_t n_rows = 0;             // designs held
  std::uint64_t n_steps = 0;            // steps held
  bool encoded_steps = false;           // a chunk file holding its steps encoded (EncodedSteps)
  int threads = 1;
  std::string pipewalker_version, job_text, job_path, job_overrides;
};

// A partial file's steps with their step arrays as stored: per array (PW_STEP_ARRAYS order) one
// HDF5 chunk per step (one design a chunk, Fletcher32), copied from file to file without decoding
// (a shard assembled from its chunk files: the two have the same step datasets).
struct StoredSteps {
  StackedSteps rows;  // design, speed, design_values, derived_values (the step arrays empty)
  std::vector<std::vector<EncodedChunk>> chunks;  // [array][step]
  std::uint64_t count() const { return rows.count(); }
};

// One chunk of results as the evaluator hands it over.
struct ChunkResult {
  std::uint64_t chunk = 0, begin = 0;
  SweepColumns columns;
  StackedSteps steps;  // "all": every design with a step; "best": the chunk's best; ascending index
  // Instead of `steps` (a whole run's "all" chunk files): the final file's chunks of its steps,
  // encoded by the workers (and steps then left empty).
  std::optional<EncodedSteps> encoded;
  // Instead of `steps` (a shard's chunks read back from its chunk files): the steps as stored.
  std::optional<StoredSteps> stored;
  double compute_seconds = 0.0;
  std::uint64_t step_count() const { return encoded ? encoded->n_rows : stored ? stored->count() : steps.count(); }
};

// Writes a partial file into `file` (created by the caller) for `chunks` holding `n_rows`
// designs and `n_steps` steps.
class PartialWriter {
 public:
  // `encoded`: a chunk file whose steps come encoded (ChunkResult::encoded), stored as they are.
  PartialWriter(hid_t file, const Job& job, const SweepMeta& meta, const SweepPart& part, bool chunk_file,
                const std::vector<std::uint64_t>& chunks, std::uint64_t n_rows, std::uint64_t n_steps,
                bool encoded = false);
  ~PartialWriter();
  PartialWriter(const PartialWriter&) = delete;
  PartialWriter& operator=(const PartialWriter&) = delete;
  // Appends one chunk (chunks in the order given to the constructor); its `stored` steps are
  // copied chunk by chunk (H5Dwrite_chunk), as they are.
  void write_chunk(const ChunkResult& chunk);
  void finish(const SweepTiming& timing);  // last: marks the file complete

 private:
  struct Impl;
  Impl* impl_;
};

// A chunk file, written as PATH.tmp, closed (checked), fsync'ed and renamed: a chunk whose
// close failed is never committed. Throws WriteError.
void write_chunk_file(const std::string& path, const Job& job, const SweepMeta& meta, const SweepPart& part,
                      const ChunkResult& chunk);

// Reads and checks a partial file's description; throws DamagedFile (or InputError for a file
// of another kind). Nothing of the data is read.
PartialInfo read_partial_info(const std::string& path);

class PartialReader {
 public:
  explicit PartialReader(const std::string& path);
  ~PartialReader();
  PartialReader(const PartialReader&) = delete;
  PartialReader& operator=(const PartialReader&) = delete;
  const PartialInfo& info() const;
  const std::string& path() const;
  // Rows [row, row + n), verified (checksums, domains, design indices = first_design..); throws
  // DamagedFile.
  void read_rows(std::uint64_t row, std::uint64_t n, std::uint64_t first_design, SweepColumns& columns);
  // Appends the stored steps of designs in [design_begin, design_end), verified.
  void read_steps(std::uint64_t design_begin, std::uint64_t design_end, StackedSteps& steps);
  // The same steps with their step arrays' chunks as stored (H5Dread_chunk, not decoded), into
  // `steps` (replaced). Verified as read_steps verifies: the rows' domains and order, and every
  // chunk's size, Fletcher32 and (supporting) 0/1 values, the chunks' checks run as `runner`'s
  // tasks (the worker threads). Throws DamagedFile (and `steps` is left empty).
  void read_stored_steps(std::uint64_t design_begin, std::uint64_t design_end, StoredSteps& steps,
                         const EncodeRunner& runner);
  std::uint64_t count_steps(std::uint64_t design_begin, std::uint64_t design_end) const;
  std::vector<std::uint64_t> step_designs() const;  // design index of every stored step
  // A chunk file's encoded steps (info().encoded_steps), verified against `meta`'s arrays
  // (structure, every chunk's Fletcher32); throws DamagedFile.
  EncodedSteps read_encoded(const SweepMeta& meta);
  // Reads everything once (rows, steps) and throws DamagedFile at the first problem; encoded
  // steps are checked against `meta`'s arrays.
  void verify(std::uint64_t chunk_size, const SweepMeta& meta);

 private:
  struct Impl;
  Impl* impl_;
};

// ---- the final sweep file ------------------------------------------------------------------

class SweepFileWriter {
 public:
  // Writes into a new `file` the common attributes, the coordinates and the per-design
  // datasets, unwritten.
  SweepFileWriter(hid_t file, const Job& job, const SweepMeta& meta);
  ~SweepFileWriter();
  SweepFileWriter(const SweepFileWriter&) = delete;
  SweepFileWriter& operator=(const SweepFileWriter&) = delete;

  // Writes the designs [begin, begin + columns.size()).
  void write(std::uint64_t begin, const SweepColumns& columns);
  // Creates /trajectories for `count` steps; then appends steps (in order), encoded with
  // `runner` (set_encode_runner), or chunks already encoded (the workers'), verified first.
  void begin_steps(std::uint64_t count);
  void write_steps(const StackedSteps& steps);
  void write_encoded_steps(const EncodedSteps& steps);
  void set_encode_runner(EncodeRunner runner);
  void finish(const SweepTiming& timing);

 private:
  struct Impl;
  Impl* impl_;
};

// ---- reading a final sweep file (report, optimize --from) ------------------------------------

struct SweepFileContents {
  std::string kind;
  SweepPart part;
  std::string instruction_set;  // the builds that computed it (SweepMeta::instruction_set)
  std::vector<AxisColumn> axes;
  std::vector<CoordinateVariable> variables;  // sampled sets, point lists, zip: the varied keys
  SweepColumns columns;  // every design, C order
};
// Reads and verifies (checksums, domains) a final sweep file; throws InputError / DamagedFile.
// `role` names the file's role in messages (e.g. "--from").
SweepFileContents read_sweep_file(const std::string& path, const std::string& role = "");

// Root string attribute of any file, or nullopt.
std::optional<std::string> read_root_string_attribute(const std::string& path, const std::string& name);

// The versions a pipewalker file records (root attributes pipewalker_version, format_version;
// "" / 0 where missing), or nullopt for a file HDF5 cannot open.
struct FileVersions {
  std::string pipewalker_version;
  int format_version = 0;
};
std::optional<FileVersions> read_file_versions(const std::string& path);

// The distinct instruction sets of `lists` (each one value or a ", "-joined list), in order of
// first appearance, ", "-joined: what a file assembled from files of these builds records.
std::string join_instruction_sets(const std::vector<std::string>& lists);

}  // namespace pw
