// pipewalker/io/partial_file.hpp — the "partial sweep" files: one format for the chunk files of
// a run in progress (OUT.chunks/chunk-NNNNNNNN.h5) and for shard files, written by the workers'
// chunks and read back, verified, by assembly, resume and merge (layout in HDF5_LAYOUT.md).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/sweep_meta.hpp"

namespace pw {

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
  std::string steps_part_file;          // ... which refers to this part file, in its directory
  int threads = 1;
  std::string pipewalker_version, job_text, job_path, job_overrides;  // "" where missing
  int format_version = 0;                                              // 0 where missing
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
  // (structure, every chunk's Fletcher32; the chunks read from the part file in the chunk file's
  // directory); throws DamagedFile.
  EncodedSteps read_encoded(const SweepMeta& meta);
  // Reads everything once (rows, steps) and throws DamagedFile at the first problem; encoded
  // steps are checked against `meta`'s arrays.
  void verify(std::uint64_t chunk_size, const SweepMeta& meta);
  // Every chunk of every dataset against its Fletcher32 (io/file_verify.hpp), but the step arrays
  // of /trajectories when `except_step_arrays` (read and checked as they are copied). DamagedFile.
  void verify_checksums(bool except_step_arrays);

 private:
  struct Impl;
  Impl* impl_;
};

}  // namespace pw
