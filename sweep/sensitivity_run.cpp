// pipewalker/sweep/sensitivity_run.cpp — see sweep/sensitivity_run.hpp.
#include "sweep/sensitivity_run.hpp"

#include "sweep/sensitivity_table.hpp"

namespace pw {

SensitivityRun run_sensitivity(const Job& job, const SweepOptions& options) {
  if (!job.sensitivity.present)
    throw InputError(job.path + ": no [sensitivity] table (expected method, n, seed, bootstrap, output and "
                     "parameters = [{ key = ..., lower = ..., upper = ... }, ...])");
  if (job.sweep.present())
    throw InputError(job.path + ": [sweep]: a sensitivity study makes its own designs from [sensitivity] parameters; "
                     "remove the [sweep] table");
  SensitivityRun run;
  run.sweep = run_sweep(job, options);
  if (run.sweep.interrupted || options.sharded()) return run;
  run.result = from_table(read_sensitivity_group(run.sweep.output));
  run.have_result = true;
  return run;
}

}  // namespace pw
