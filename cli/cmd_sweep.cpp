// pipewalker sweep JOB.toml [-o OUT.h5] [-j N] [--resume] [--force] [--quiet] [--set KEY=VALUE]...
//                 [--shard K/N] — V over the job's [sweep] grid, in parallel, resumable.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli/commands.hpp"
#include "cli/runs.hpp"
#include "cli/stop_signal.hpp"
#include "cli/shell.hpp"
#include "io/job.hpp"
#include "sweep/run.hpp"

namespace pw::cli {
namespace {

struct SweepCliOptions {
  std::string job, output, shard;
  std::vector<std::string> sets;
  int threads = 0;
  bool resume = false, force = false, quiet = false;
};


void run(const SweepCliOptions& o) {
  SweepOptions opt;
  opt.output = o.output;
  opt.threads = o.threads;
  opt.resume = o.resume;
  opt.force = o.force;
  opt.quiet = o.quiet;
  if (!o.shard.empty()) std::tie(opt.shard_index, opt.shard_count) = parse_shard(o.shard);
  opt.validate();  // before reading the job
  const Job job = load_job(o.job, o.sets);
  opt.stop = &install_stop_handlers();
  const SweepSummary s = sweep_job(job, opt);  // the output checked before any computing (as pw.sweep)
  if (s.interrupted) {
    report_interrupted(s, resume_command("sweep", o.job, o.sets, o.output, o.shard, o.force));
    return;
  }
  if (s.computed == 0 && s.skipped == 0 && s.chunks_total > 0) {
    if (!o.quiet) std::fprintf(stderr, "pipewalker: %s is already complete\n", s.output.c_str());
    std::printf("%s\n", s.output.c_str());
    return;
  }
  if (!o.quiet) std::fprintf(stderr, "%s\n", summary_line(s).c_str());
  std::printf("wrote %s\n", s.output.c_str());
}

const CommandRegistration registration(30, "sweep", [](CLI::App& app) {
  auto o = std::make_shared<SweepCliOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "V over the grid of the job's [sweep] axes, in parallel, resumable, into HDF5");
  cmd->add_option("job", o->job, "Job file (TOML) with a [sweep] table")->required()->check(refuse_empty);
  cmd->add_option("-o,--output", o->output,
                  "Output HDF5 file (default: [output] file, else results/<job stem>.h5; with --shard "
                  "results/<stem>.shard-K-of-N.h5)")
      ->check(refuse_empty);
  cmd->add_option("-j,--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::Range(1, 4096));
  cmd->add_flag("--resume", o->resume, "Continue an interrupted run of this job, reusing its finished chunks");
  cmd->add_flag("--force", o->force, "Overwrite an existing output / discard an interrupted run");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress or summary on stderr");
  cmd->add_option("--set", o->sets, "Override a job key, KEY=VALUE with VALUE in TOML syntax (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  cmd->add_option("--shard", o->shard, "Compute only shard K of N (chunks c with c mod N = K-1), 1-based")
      ->type_name("K/N")
      ->check(refuse_empty);
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli
