// pipewalker simulate JOB.toml --speed V -o OUT.h5 [--force] [--set KEY=VALUE]... — one step at
// speed V (the paper's simulation, section 5) written as an HDF5 "step" file (io/HDF5_LAYOUT.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "app/simulate.hpp"
#include "cli/shell.hpp"
#include "io/job.hpp"
#include "io/output_safety.hpp"
#include "io/step_file.hpp"

namespace pw::cli::cmd_simulate {
namespace {

using namespace pw::app;

struct SimulateOptions {
  std::string job;
  std::vector<std::string> sets;
  double speed = 0.0;
  std::string output;
  bool force = false;
};

void run_simulate(const SimulateOptions& o) {
  check_simulate_speed(o.speed);  // before reading the job
  const Job job = load_job(o.job, o.sets);
  if (char b[160]; o.speed > job.design.solver.v_max && std::snprintf(b, sizeof b, "--speed: %g m/s is above solver.v_max = %g m/s", o.speed, job.design.solver.v_max))
    throw InputError(b);
  check_output_path(o.output, {{"job file", o.job}}, "output");
  remove_stale_part_files(o.output);
  const SimulateRun run = simulate_job(job, o.speed);
  for (const auto& w : run.warnings) std::fprintf(stderr, "pipewalker: warning: %s\n", w.c_str());
  write_step_file(o.output, o.force, job, run.model, run.step);
  std::printf("wrote %s: one step at v = %g m/s, T = %.6g s, %d samples\n", o.output.c_str(), o.speed, run.step.period,
              run.step.n_samples);
}

const CommandRegistration registration(20, "simulate", [](CLI::App& app) {
  auto opts = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Simulate one step of a design at a given speed and write it to HDF5");
  cmd->add_option("job", opts->job, "Job file (TOML)")->required()->check(refuse_empty);
  cmd->add_option("--speed", opts->speed, "Walking speed v [m/s], > 0")->required();
  cmd->add_option("-o,--output", opts->output, "Output HDF5 file")->required()->check(refuse_empty);
  cmd->add_flag("--force", opts->force, "Overwrite an existing output file");
  cmd->add_option("--set", opts->sets, "Override a job key, KEY=VALUE with VALUE in TOML syntax (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  cmd->callback([opts] { run_simulate(*opts); });
});

}  // namespace
}  // namespace pw::cli::cmd_simulate
