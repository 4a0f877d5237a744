// pipewalker optimize JOB.toml [--from SWEEP.h5] [-o OUT.h5] [--force] [--json] [--set KEY=VALUE]...
// — refine V_exact over the job's [optimize] variables with NLopt, from the best designs of a
// sweep file or the job's listed starts, and write /optimum (io/HDF5_LAYOUT.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "app/optimize.hpp"
#include "cli/shell.hpp"
#include "io/job.hpp"

namespace pw::cli::cmd_optimize {
namespace {

using namespace pw::app;

struct OptimizeCliOptions {
  std::string job, from, output;
  std::vector<std::string> sets;
  bool force = false, json = false;
};

void run_optimize(const OptimizeCliOptions& o) {
  const Job job = load_job(o.job, o.sets);
  const OptimizeRun run = optimize_job(job, {o.from, o.output, o.force});
  for (const auto& w : run.warnings) std::fprintf(stderr, "pipewalker: warning: %s\n", w.c_str());
  std::fputs((o.json ? run.json : run.text).c_str(), stdout);
}

const CommandRegistration registration(60, "optimize", [](CLI::App& app) {
  auto opts = std::make_shared<OptimizeCliOptions>();
  CLI::App* cmd = app.add_subcommand("optimize", "Refine the best design with NLopt on the exact V (the job's [optimize])");
  cmd->add_option("job", opts->job, "Job file (TOML) with an [optimize] table")->required()->check(refuse_empty);
  cmd->add_option("--from", opts->from, "Sweep file (HDF5): start from its best [optimize] best designs")->check(refuse_empty);
  cmd->add_option("-o,--output", opts->output, "Output HDF5 file (default: [output] file, else results/<job stem>.h5)")
      ->check(refuse_empty);
  cmd->add_flag("--force", opts->force, "Overwrite an existing output file");
  cmd->add_flag("--json", opts->json, "Print one JSON object instead of text");
  cmd->add_option("--set", opts->sets, "Override a job key, KEY=VALUE with VALUE in TOML syntax (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  cmd->callback([opts] { run_optimize(*opts); });
});

}  // namespace
}  // namespace pw::cli::cmd_optimize
