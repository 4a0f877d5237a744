// pipewalker speed JOB.toml [--set KEY=VALUE]... [--json] — V of one design (section 5).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <algorithm>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "app/speed.hpp"
#include "cli/shell.hpp"
#include "core/drive_limits.hpp"
#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "io/job.hpp"

namespace pw::cli::cmd_speed {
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

std::string fixed(double v, const char* fmt) {
  if (!std::isfinite(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

// With [scenarios]: one row per scenario (its keys, V, V_exact, status, what binds or breaks),
// the worst marked, then the worst and the mean.
void print_scenarios(const SpeedRun& run) {
  const PointSet& p = run.scenario_set.points;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> head{"scenario"};
  head.insert(head.end(), p.keys.begin(), p.keys.end());
  for (const char* h : {"V", "V_exact", "status", "binding or broken condition"}) head.emplace_back(h);
  rows.push_back(head);
  for (std::size_t s = 0; s < run.scenarios.size(); ++s) {
    const SpeedResult& r = run.scenarios[s];
    std::vector<std::string> row{std::to_string(s) + (s == run.worst_scenario ? " *" : "")};
    for (std::size_t c = 0; c < p.rank(); ++c) row.push_back(fixed(p.value(s, c), "%.6g"));
    row.push_back(r.feasible ? fixed(r.V, "%.6g") : "-");
    row.push_back(r.feasible ? fixed(r.V_exact, "%.10g") : "-");
    row.emplace_back(word(r.status));
    if (r.binding.named()) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "leg %d, %s, %s, t/T = %.4g", r.binding.leg + 1, joint_name(r.binding.joint).data(),
                    std::string(word(r.binding.condition)).c_str(), r.binding.phase);
      row.emplace_back(buf);
    } else {
      row.push_back(r.condition);
    }
    rows.push_back(std::move(row));
  }
  std::vector<std::size_t> w(head.size(), 0);
  for (const auto& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c) w[c] = std::max(w[c], r[c].size());
  std::printf("\n%zu scenarios (* the worst: its V, status and binding limit are the design's)\n", run.scenarios.size());
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t c = 0; c < r.size(); ++c)
      line += (c ? "  " : "") + (c + 1 == r.size() ? r[c] : r[c] + std::string(w[c] - r[c].size(), ' '));
    std::printf("%s\n", line.c_str());
  }
  std::printf("worst      scenario %zu (%s)\n", run.worst_scenario, run.scenario_set.describe(run.worst_scenario).c_str());
  std::printf("V_exact_mean %s m/s (over the scenarios)\n", fixed(run.V_exact_mean, "%.10g").c_str());
}

void run_speed(const SpeedOptions& o) {
  const Job job = load_job(o.job, o.sets);
  const SpeedRun run = speed_job(job);
  if (o.json) {
    std::fputs(speed_json(run).c_str(), stdout);
  } else {
    print_human(o, run.model, run.result, run.seconds);
    if (run.scenario_set.present()) print_scenarios(run);
  }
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
}  // namespace pw::cli::cmd_speed
