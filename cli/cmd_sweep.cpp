// pipewalker sweep JOB.toml [-o OUT.h5] [-j N] [--resume] [--force] [--quiet] [--set KEY=VALUE]...
//                 [--shard K/N] — V over the job's [sweep] grid, in parallel, resumable.
#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

#include "cli/commands.hpp"
#include "app/stop_signal.hpp"
#include "app/sweep.hpp"
#include "cli/interrupted.hpp"
#include "cli/study_options.hpp"
#include "io/job.hpp"
#include "sweep/run.hpp"

namespace pw::cli::cmd_sweep {
namespace {

void run(const StudyCliOptions& o) {
  SweepOptions opt = app::sweep_options(o.request);  // before reading the job
  const Job job = load_job(o.job, o.sets);
  opt.stop = &app::install_stop_handlers();
  const SweepSummary s = app::sweep_job(job, opt);  // the output checked before any computing (as pw.sweep)
  if (s.interrupted) {
    report_interrupted(s, resume_command("sweep", o));
    return;
  }
  if (s.computed == 0 && s.skipped == 0 && s.chunks_total > 0) {
    if (!o.request.quiet) std::fprintf(stderr, "pipewalker: %s is already complete\n", s.output.c_str());
    std::printf("%s\n", s.output.c_str());
    return;
  }
  if (!o.request.quiet) std::fprintf(stderr, "%s\n", summary_line(s).c_str());
  std::printf("wrote %s\n", s.output.c_str());
}

const CommandRegistration registration(30, "sweep", [](CLI::App& app) {
  auto o = std::make_shared<StudyCliOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "V over the grid of the job's [sweep] axes, in parallel, resumable, into HDF5");
  add_study_options(cmd, *o, "with a [sweep] table",
                    "Output HDF5 file (default: [output] file, else results/<job stem>.h5; with --shard "
                    "results/<stem>.shard-K-of-N.h5)");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli::cmd_sweep
