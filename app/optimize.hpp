// pipewalker/app/optimize.hpp — `optimize`: refine the job's objective over its [optimize]
// variables with NLopt, from the best designs of a sweep file or the job's listed starts, and
// write /optimum (io/HDF5_LAYOUT.md).
#pragma once

#include <string>
#include <vector>

#include <memory>
#include <optional>

#include "io/job.hpp"
#include "io/optimize_file.hpp"

namespace pw::app {

// Default output: [output] file, else results/<job stem>.h5. Throws InputError.
struct OptimizeRequest {
  std::string from, output;
  bool force = false;
  bool write_file = true;  // false: no file (output unused); the run hands the record over instead
};
struct OptimizeRun {
  std::string output;   // the file written ("" without one)
  std::string json;     // what --json prints
  std::string text;     // what the command prints otherwise
  std::vector<std::string> warnings;
  std::optional<OptimumRecord> record;  // without a file: what it would hold, its step's model and step
  std::optional<Model> model;
  std::shared_ptr<const StepTrajectory> step;
};
OptimizeRun optimize_job(const Job& job, const OptimizeRequest& request);

}  // namespace pw::app
