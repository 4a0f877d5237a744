// pipewalker/sweep/run.hpp — running a sweep: parallel, chunked, resumable, sharded; merging.
//
// Each finished chunk goes to its own file in OUT.chunks/ (written atomically) and, for a whole
// run, into the output being filled; at the end the output is renamed into place and the
// directory removed. `resume` reuses the chunks of an interrupted run of the same job. The stop
// flag (set from a signal handler) is checked between small blocks of designs: finished chunks
// are kept, the run returns interrupted.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "io/job.hpp"
#include "sweep/design_set.hpp"
#include "sweep/grid.hpp"

namespace pw {

struct SweepOptions {
  std::string output;      // file to write; empty: default_sweep_output(job, shard)
  int threads = 0;         // 0: all hardware threads
  bool resume = false;     // reuse the chunks of an interrupted run of this job
  bool force = false;      // overwrite an existing output / discard an existing chunk directory
  bool quiet = false;      // no progress on stderr
  int shard_index = 0;     // K of --shard K/N (1-based); 0: no sharding
  int shard_count = 0;     // N
  const std::atomic<bool>* stop = nullptr;  // set to stop early (SIGINT/SIGTERM)

  // Throws InputError for bad values (threads < 0, K outside 1..N, ...).
  void validate() const;
  bool sharded() const { return shard_count > 0; }
};

// "K/N" -> (K, N); throws InputError.
std::pair<int, int> parse_shard(const std::string& text);

// results/<job stem>.h5, or [output] file; for a job that describes several studies, the
// study's name before the extension for each but the sweep (results/<stem>.sensitivity.h5); with
// a shard, ".shard-K-of-N" before the extension.
std::string default_sweep_output(const Job& job, int shard_index = 0, int shard_count = 0);

// The chunk directory of an output file: OUT + ".chunks".
std::string chunk_directory(const std::string& output);

struct SweepSummary {
  std::string output;
  std::uint64_t n_designs = 0;        // in the grid (or this shard)
  std::uint64_t computed = 0;         // designs computed by this run
  std::uint64_t skipped = 0;          // designs reused from chunks of an earlier run
  std::uint64_t chunks_done = 0, chunks_total = 0;
  double compute_seconds = 0.0;       // this run's evaluation time
  double encode_seconds = 0.0;        // compressing trajectories in the workers ("all"), after each chunk
  double encode_cpu_seconds = 0.0;    // the same as CPU time summed over the workers (what compression alone costs)
  double write_seconds = 0.0;         // time the run spent writing: waiting for chunk files, assembly
  double chunk_write_seconds = 0.0;   // chunk files written in the background (overlaps computing)
  double output_rows_seconds = 0.0;   // computed chunks put in the output, in the background too
  double assemble_seconds = 0.0;      // stage 5: the rest of the output (chunks of earlier runs), after computing (in write_seconds)
  double run_seconds = 0.0;
  double prepare_seconds = 0.0;       // checking the grid, reading finished chunks (part of run_seconds)
  double designs_per_second = 0.0;    // computed / compute_seconds
  int threads = 1;
  std::uint64_t scenarios = 1;        // each design evaluated in this many scenarios ([scenarios])
  bool interrupted = false;           // stopped early; resume with --resume
};

// Checks the job for a sweep (axes, trajectory output), throws InputError before any work.
SweepGrid check_sweep_job(const Job& job, const std::atomic<bool>* stop = nullptr);
// The same for any design set (grid with zip, sampled set, point list, [sensitivity] designs).
std::unique_ptr<DesignSet> check_sweep_design_set(const Job& job, const std::atomic<bool>* stop = nullptr);

SweepSummary run_sweep(const Job& job, const SweepOptions& options);

struct MergeOptions {
  std::string output;
  std::vector<std::string> shards;
  bool force = false;
  bool quiet = false;
  const std::atomic<bool>* stop = nullptr;  // set to stop (SIGINT/SIGTERM): nothing is written
};

// Assembles shard files into the file a one-machine run writes. Throws InputError naming
// mismatched, missing, duplicate or unfinished shards. Stopped: returns interrupted, no output.
SweepSummary merge_shards(const MergeOptions& options);

// The line "N designs in X s (Y designs/s, j threads); writing Z s (p% of run)".
std::string summary_line(const SweepSummary& s);

}  // namespace pw
