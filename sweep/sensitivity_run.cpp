// pipewalker/sweep/sensitivity_run.cpp — see sweep/sensitivity_run.hpp.
#include "sweep/sensitivity_run.hpp"

#include "sweep/sensitivity_table.hpp"

namespace pw {

SensitivityRun run_sensitivity(const Job& given, const SweepOptions& options) {
  if (!given.sensitivity.present)
    throw InputError(given.path + ": no [sensitivity] table (expected method, n, seed, bootstrap, output and "
                     "parameters = [{ key = ..., lower = ..., upper = ... }, ...])");
  Job job = given;
  job.study = Study::Sensitivity;  // its own designs, whatever else the job describes ([sweep], [uncertainty])
  SensitivityRun run;
  run.sweep = run_sweep(job, options);
  if (run.sweep.interrupted || options.sharded()) return run;
  run.result = from_table(read_sensitivity_group(run.sweep.output));
  run.result.parameters = job.sensitivity.parameters;  // with their distributions (the file is of this job)
  run.have_result = true;
  return run;
}

}  // namespace pw
