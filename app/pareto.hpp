// pipewalker/app/pareto.hpp — `pareto`: the trade-off front of the job's [pareto] objectives over
// its variables (pagmo2: optim/pareto_adapter.hpp), each population evaluated by the sweep's
// evaluation on TBB (app/design_outputs.hpp), checkpointed after every generation, written to
// /pareto (io/HDF5_LAYOUT.md).
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "io/job.hpp"

namespace pw::app {

struct ParetoRequest {
  std::string output;  // -o; empty: [output] file, else results/<job stem>.h5
  int threads = 0;     // -j; 0: all cores
  bool resume = false, force = false, quiet = false;
  const std::atomic<bool>* stop = nullptr;
};

struct ParetoRunResult {
  std::string output;       // the file written (empty when interrupted)
  std::string checkpoint;   // the checkpoint file (kept when interrupted)
  bool interrupted = false;
  int generations = 0;      // completed
  long evaluations = 0;
  double seconds = 0.0, evaluation_seconds = 0.0;
  double algorithm_seconds = 0.0, bookkeeping_seconds = 0.0, checkpoint_seconds = 0.0;  // optim/pareto_adapter.hpp
  std::string json;         // what --json prints
  std::string text;         // what the command prints otherwise
};

// The checkpoint next to an output: OUT.checkpoint.
std::string pareto_checkpoint_path(const std::string& output);

// Throws InputError for a job without [pareto], a bad output, an existing output or checkpoint
// without --force (a checkpoint continues with --resume).
ParetoRunResult pareto_job(const Job& job, const ParetoRequest& request);

}  // namespace pw::app
