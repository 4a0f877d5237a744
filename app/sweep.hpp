// pipewalker/app/sweep.hpp — `sweep` and `sensitivity` (and Python's pw.sweep): the run's options
// from what a user gives, the checks before any computing, then the run.
#pragma once

#include <atomic>
#include <string>

#include "io/job.hpp"
#include "sweep/run.hpp"

namespace pw::app {

// What a user gives a sweep-like command (the CLI's options, pw.sweep's arguments).
struct SweepRequest {
  std::string output;  // -o; empty: the job's default
  std::string shard;   // --shard K/N; empty: the whole run
  int threads = 0;     // -j; 0: all cores
  bool resume = false, force = false, quiet = false;
  const std::atomic<bool>* stop = nullptr;
};
// The run's options, checked (InputError for a bad shard, thread count, ...).
SweepOptions sweep_options(const SweepRequest& request);

// Before any computing: `options` valid, no --set of an axis key, and the output (options.output,
// else the job's default for its shard) neither empty, nor a directory or ending in '/', nor the
// job file (even with --force), and in a writable directory; partial files of dead runs for it
// removed. Returns the output path; throws InputError.
std::string check_sweep_output(const Job& job, const SweepOptions& options);
// check_sweep_output, then run_sweep.
SweepSummary sweep_job(const Job& job, const SweepOptions& options);

}  // namespace pw::app
