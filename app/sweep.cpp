// What `pipewalker sweep` (and `sensitivity`) and Python's pw.sweep check before any computing,
// then the run (app/sweep.hpp).
#include "app/sweep.hpp"

#include "io/output_safety.hpp"

namespace pw::app {

SweepOptions sweep_options(const SweepRequest& r) {
  SweepOptions opt;
  opt.output = r.output;
  opt.threads = r.threads;
  opt.resume = r.resume;
  opt.force = r.force;
  opt.quiet = r.quiet;
  opt.stop = r.stop;
  if (!r.shard.empty()) std::tie(opt.shard_index, opt.shard_count) = parse_shard(r.shard);
  opt.validate();
  return opt;
}

std::string check_sweep_output(const Job& job, const SweepOptions& options) {
  options.validate();
  refuse_overrides_of_axes(job);
  const std::string out =
      options.output.empty() ? default_sweep_output(job, options.shard_index, options.shard_count) : options.output;
  // never one of the job's inputs (the job file, its points CSV), even with --force
  std::vector<InputFile> inputs{{"job file", job.path}};
  if (job.sweep.points && !job.sweep.points->resolved_path.empty())
    inputs.push_back({"points file", job.sweep.points->resolved_path});
  check_output_path(out, inputs, "output");
  remove_stale_part_files(out);
  return out;
}

SweepSummary sweep_job(const Job& job, const SweepOptions& options) {
  check_sweep_output(job, options);
  return run_sweep(job, options);
}

}  // namespace pw::app
