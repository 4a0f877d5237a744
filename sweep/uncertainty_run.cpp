// pipewalker/sweep/uncertainty_run.cpp — see sweep/uncertainty_run.hpp.
#include "sweep/uncertainty_run.hpp"

#include "sweep/uncertainty_table.hpp"

namespace pw {

UncertaintyRun run_uncertainty(const Job& given, const SweepOptions& options) {
  if (!given.uncertainty.present)
    throw InputError(given.path + ": no [uncertainty] table (expected method, n, seed, output, quantiles, thresholds "
                     "and parameters = [{ key = ..., distribution = ..., ... }, ...])");
  Job job = given;
  job.study = Study::Uncertainty;
  UncertaintyRun run;
  run.sweep = run_sweep(job, options);
  if (run.sweep.interrupted || options.sharded()) return run;
  run.result = from_table(read_uncertainty_group(run.sweep.output));
  run.result.parameters = job.uncertainty.parameters;  // with their distributions (the file is of this job)
  run.have_result = true;
  return run;
}

}  // namespace pw
