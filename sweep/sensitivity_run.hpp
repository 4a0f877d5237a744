// pipewalker/sweep/sensitivity_run.hpp — `pipewalker sensitivity`: the [sensitivity] study's
// designs evaluated on the sweep machinery, then analysed (sweep/sensitivity_study.hpp).
#pragma once

#include <atomic>
#include <string>

#include "io/job.hpp"
#include "sweep/sensitivity_study.hpp"

namespace pw {

struct SensitivityRunOptions {
  std::string output;   // empty: default_sweep_output(job)
  int threads = 0;      // 0: all cores
  bool resume = false, force = false, quiet = false;
  const std::atomic<bool>* stop = nullptr;
};

struct SensitivityRun {
  SensitivityResult result;
  std::string output;        // the file written ("" when none)
  bool interrupted = false;
  double compute_seconds = 0, run_seconds = 0;
};

// Throws InputError for a job without [sensitivity] or with a [sweep] table (the study's designs
// are its own), and for an output without variance.
SensitivityRun run_sensitivity(const Job& job, const SensitivityRunOptions& options);

}  // namespace pw
