// pipewalker/app/optimize.hpp — `optimize`: refine the job's objective over its [optimize]
// variables with NLopt, from the best designs of a sweep file or the job's listed starts, and
// write /optimum (io/HDF5_LAYOUT.md).
#pragma once

#include <string>
#include <vector>

#include "io/job.hpp"

namespace pw::app {

// Default output: [output] file, else results/<job stem>.h5. Throws InputError.
struct OptimizeRequest {
  std::string from, output;
  bool force = false;
};
struct OptimizeRun {
  std::string output;   // the file written
  std::string json;     // what --json prints
  std::string text;     // what the command prints otherwise
  std::vector<std::string> warnings;
};
OptimizeRun optimize_job(const Job& job, const OptimizeRequest& request);

}  // namespace pw::app
