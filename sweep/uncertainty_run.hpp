// pipewalker/sweep/uncertainty_run.hpp — `pipewalker uncertainty`: the [uncertainty] study's
// designs (n points on the parameters' distributions) evaluated by run_sweep as a design set, so
// the run is chunked, resumable and shardable like any sweep; the final file carries the
// /uncertainty group (written at assembly, also by `pipewalker merge`), read back here.
#pragma once

#include "io/job.hpp"
#include "sweep/run.hpp"
#include "sweep/uncertainty_study.hpp"

namespace pw {

struct UncertaintyRun {
  UncertaintyResult result;
  SweepSummary sweep;        // output, designs, timing (interrupted: resume with --resume)
  bool have_result = false;  // false for an interrupted run or a shard
};

// Runs the job's [uncertainty] study (job.study set to it). Throws InputError for a job without
// [uncertainty] and when the estimates cannot be computed (the file is still written).
UncertaintyRun run_uncertainty(const Job& job, const SweepOptions& options);

}  // namespace pw
