// pipewalker speed JOB.toml [--set KEY=VALUE]... [--json] — V of one design (section 5).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "app/speed.hpp"
#include "cli/shell.hpp"
#include "core/drive_limits.hpp"
#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "io/job.hpp"

namespace pw::cli {
namespace {

using namespace pw::app;

struct SpeedOptions {
  std::string job;
  std::vector<std::string> sets;
  bool json = false;
};


void print_human(const SpeedOptions& o, const Model& model, const SpeedResult& r, double seconds) {
  std::printf("job        %s\n", o.job.c_str());
  if (r.feasible) {
    std::printf("V          %.6g m/s\n", r.V);
    if (std::isfinite(r.V_exact)) std::printf("V_exact    %.10g m/s\n", r.V_exact);
    else std::printf("V_exact    -  (scan mode)\n");
  } else {
    std::printf("V          -  (gait infeasible)\n");
  }
  std::printf("status     %s\n", std::string(word(r.status)).c_str());
  if (!r.feasible && !r.condition.empty()) std::printf("condition  %s\n", r.condition.c_str());
  if (r.binding.named())
    std::printf("binding    leg %d, %s, %s, at t/T = %.4g\n", r.binding.leg + 1, joint_name(r.binding.joint).data(),
                std::string(word(r.binding.condition)).c_str(), r.binding.phase);
  std::printf("mode       %s (kappa %s, dv %.6g m/s, %d samples)\n", word(model.design.solver.mode).data(),
              word(model.design.solver.kappa).data(), model.design.solver.dv, model.design.solver.samples);
  std::printf("time       %.3g s\n", seconds);
}

void run_speed(const SpeedOptions& o) {
  const Job job = load_job(o.job, o.sets);
  const SpeedRun run = speed_job(job);
  if (o.json) std::fputs(speed_json(run.model, run.result, run.seconds).c_str(), stdout);
  else print_human(o, run.model, run.result, run.seconds);
  // An infeasible design is an answer, not an error: exit 0.
}

const CommandRegistration registration(10, "speed", [](CLI::App& app) {
  auto opts = std::make_shared<SpeedOptions>();
  CLI::App* cmd = app.add_subcommand("speed", "Maximum admissible speed V of one design (exact or scan mode)");
  cmd->add_option("job", opts->job, "Job file (TOML)")->required()->check(refuse_empty);
  cmd->add_option("--set", opts->sets, "Override a job key, KEY=VALUE with VALUE in TOML syntax (repeatable)")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  cmd->add_flag("--json", opts->json, "Print one JSON object instead of text");
  cmd->callback([opts] { run_speed(*opts); });
});

}  // namespace
}  // namespace pw::cli
