// pipewalker simulate JOB.toml --speed V -o OUT.h5 [--force] [--set KEY=VALUE]... — one step at
// speed V (the paper's simulation, section 5) written as an HDF5 "step" file (io/HDF5_LAYOUT.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/shell.hpp"
#include "core/drive_limits.hpp"
#include "core/gait.hpp"
#include "core/model.hpp"
#include "core/step.hpp"
#include "io/job.hpp"
#include "io/output_safety.hpp"
#include "io/step_file.hpp"

namespace pw::cli {
namespace {

struct SimulateOptions {
  std::string job;
  std::vector<std::string> sets;
  double speed = 0.0;
  std::string output;
  bool force = false;
};

void run_simulate(const SimulateOptions& o) {
  if (!std::isfinite(o.speed) || o.speed <= 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", o.speed);
    throw InputError(std::string("--speed: expected a positive, finite speed in m/s, got ") + buf);
  }
  const Job job = load_job(o.job, o.sets);
  check_output_path(o.output, {{"job file", o.job}}, "output");
  remove_stale_part_files(o.output);
  const Model model = make_model(job.design);

  const GaitCheck gait = check_gait(model);
  if (!gait.feasible)
    std::fprintf(stderr, "pipewalker: warning: the gait is infeasible (%s); simulating anyway\n", gait.condition.c_str());

  const StepTrajectory step = simulate_step(model, o.speed);
  if (!step.ok) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", o.speed);
    throw InputError(o.job + ": cannot simulate at v = " + buf + " m/s: " + step.problem);
  }

  const LimitsCheck limits = check_limits(model, step);
  if (!limits.ok && limits.leg >= 0)
    std::fprintf(stderr, "pipewalker: warning: drive limits broken at v = %g m/s: leg %d %s, %s, at t/T = %.4g\n",
                 o.speed, limits.leg + 1, limits.joint == 0 ? "hip" : "knee",
                 std::string(condition_name(static_cast<LimitCondition>(limits.condition))).c_str(),
                 double(limits.sample) / double(model.design.solver.samples));

  write_file_atomically(o.output, o.force, [&](hid_t file) {
    write_common_attributes(file, "step", job);
    write_step(file, model, step);
  });
  std::printf("wrote %s: one step at v = %g m/s, T = %.6g s, %d samples\n", o.output.c_str(), o.speed, step.period,
              step.n_samples);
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
}  // namespace pw::cli
