// pipewalker/io/sweep_file.hpp — a sweep's HDF5 files (layout in HDF5_LAYOUT.md): the final
// file, and the "partial sweep" files (one format for the chunk files of a run in progress and
// for shard files) it is assembled from.
//
// Writers only write: results, the steps and the values each stored design was evaluated with
// all come in with the call. Readers verify: every dataset's Fletcher32 checksum, and every
// value against its field's domain (io/sweep_fields.hpp); anything wrong is a DamagedFile.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/job.hpp"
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
};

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
  int threads = 1;
  std::string pipewalker_version, job_text, job_path, job_overrides;
};

// One chunk of results as the evaluator hands it over.
struct ChunkResult {
  std::uint64_t chunk = 0, begin = 0;
  SweepColumns columns;
  StackedSteps steps;  // "all": every design with a step; "best": the chunk's best; ascending index
  double compute_seconds = 0.0;
};

// Writes a partial file into `file` (created by the caller) for `chunks` holding `n_rows`
// designs and `n_steps` steps.
class PartialWriter {
 public:
  PartialWriter(hid_t file, const Job& job, const SweepMeta& meta, const SweepPart& part, bool chunk_file,
                const std::vector<std::uint64_t>& chunks, std::uint64_t n_rows, std::uint64_t n_steps);
  ~PartialWriter();
  PartialWriter(const PartialWriter&) = delete;
  PartialWriter& operator=(const PartialWriter&) = delete;
  // Appends one chunk (chunks in the order given to the constructor).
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
  std::uint64_t count_steps(std::uint64_t design_begin, std::uint64_t design_end) const;
  std::vector<std::uint64_t> step_designs() const;  // design index of every stored step
  // Reads everything once (rows, steps) and throws DamagedFile at the first problem.
  void verify(std::uint64_t chunk_size);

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
  // Creates /trajectories for `count` steps; then appends steps (in order).
  void begin_steps(std::uint64_t count);
  void write_steps(const StackedSteps& steps);
  void finish(const SweepTiming& timing);

 private:
  struct Impl;
  Impl* impl_;
};

// ---- reading a final sweep file (report, optimize --from) ------------------------------------

struct SweepFileContents {
  std::string kind;
  SweepPart part;
  std::vector<AxisColumn> axes;
  SweepColumns columns;  // every design, C order
};
// Reads and verifies (checksums, domains) a final sweep file; throws InputError / DamagedFile.
// `role` names the file's role in messages (e.g. "--from").
SweepFileContents read_sweep_file(const std::string& path, const std::string& role = "");

// Root string attribute of any file, or nullopt.
std::optional<std::string> read_root_string_attribute(const std::string& path, const std::string& name);

}  // namespace pw
