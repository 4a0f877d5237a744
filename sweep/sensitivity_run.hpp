// pipewalker/sweep/sensitivity_run.hpp — `pipewalker sensitivity`: the [sensitivity] study's
// designs (Saltelli's or Morris's) evaluated by run_sweep as a design set, so the run is
// chunked, resumable and shardable like any sweep; the final file carries the /sensitivity
// group (written at assembly, also by `pipewalker merge`), read back here.
#pragma once

#include <string>

#include "io/job.hpp"
#include "sweep/run.hpp"
#include "sweep/sensitivity_study.hpp"

namespace pw {

struct SensitivityRun {
  SensitivityResult result;
  SweepSummary sweep;       // output, designs, timing (interrupted: resume with --resume)
  bool have_result = false; // false for an interrupted run or a shard
};

// Runs the job's [sensitivity] study (job.study set to it: a [sweep] or [uncertainty] table of
// the same job is left to its own command). Throws InputError for a job without [sensitivity]
// and when the indices cannot be computed (the file is still written).
SensitivityRun run_sensitivity(const Job& job, const SweepOptions& options);

}  // namespace pw
