// pipewalker pareto JOB.toml [-o OUT.h5] [--json] [-j N] [--resume] [--force] [--quiet] [--set ...]
// — the trade-off front of the job's [pareto] objectives (pagmo2), written to /pareto.
#include <cstdio>
#include <memory>

#include "app/pareto.hpp"
#include "app/stop_signal.hpp"
#include "cli/commands.hpp"
#include "cli/study_options.hpp"
#include "io/job.hpp"

namespace pw::cli::cmd_pareto {
namespace {

void run(const StudyCliOptions& o) {
  if (!o.request.shard.empty()) throw InputError("--shard: pareto runs on one machine (each generation needs the last)");
  const Job job = load_job(o.job, o.sets);
  app::ParetoRequest req;
  req.output = o.request.output;
  req.threads = o.request.threads;
  req.resume = o.request.resume;
  req.force = o.request.force;
  req.quiet = o.request.quiet;
  req.stop = &app::install_stop_handlers();
  const app::ParetoRunResult r = app::pareto_job(job, req);
  if (r.interrupted) {
    std::fprintf(stderr, "pipewalker: pareto stopped after generation %d; continue with: %s\n", r.generations,
                 resume_command("pareto", o).c_str());
    std::exit(128 + app::stop_signal());
  }
  std::fputs((o.json ? r.json : r.text).c_str(), stdout);
}

const CommandRegistration registration(75, "pareto", [](CLI::App& app) {
  auto opts = std::make_shared<StudyCliOptions>();
  CLI::App* cmd = app.add_subcommand("pareto", "Trade-off front of the job's [pareto] objectives (pagmo2: NSGA-II, MOEA/D, NSPSO)");
  add_study_options(cmd, *opts, "with a [pareto] table", "Output HDF5 file (default: [output] file, else results/<job stem>.h5)",
                    /*json=*/true);
  cmd->callback([opts] { run(*opts); });
});

}  // namespace
}  // namespace pw::cli::cmd_pareto
