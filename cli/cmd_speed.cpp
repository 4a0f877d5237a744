// pipewalker speed JOB.toml [--set KEY=VALUE]... [--json] — V of one design (section 5).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "cli/shell.hpp"
#include "core/drive_limits.hpp"
#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "io/job.hpp"

#include <nlohmann/json.hpp>

namespace pw::cli {
namespace {

struct SpeedOptions {
  std::string job;
  std::vector<std::string> sets;
  bool json = false;
};

// Per-joint margins at V_exact as a named object: legs 1..8, each with its hip and knee value.
nlohmann::ordered_json json_margins(const std::array<std::array<double, 2>, kLegs>& m, const char* units,
                                    const char* description) {
  nlohmann::ordered_json legs = nlohmann::ordered_json::array();
  for (int i = 0; i < kLegs; ++i) legs.push_back({{"leg", i + 1}, {"hip", m[i][0]}, {"knee", m[i][1]}});
  return {{"units", units}, {"description", description}, {"legs", std::move(legs)}};
}

const char* joint_name(int joint) { return joint == 0 ? "hip" : "knee"; }
const char* kappa_name(KappaRule k) { return k == KappaRule::Quarter ? "quarter" : "minmax"; }
const char* mode_name(SpeedMode m) { return m == SpeedMode::Exact ? "exact" : "scan"; }

// One JSON object (nlohmann-json: numbers in their shortest round-trip form, NaN as null).
void print_json(const Model& model, const SpeedResult& r, double seconds) {
  using nlohmann::ordered_json;
  const bool has_binding = r.binding.leg >= 0 && r.binding.condition != LimitCondition::None;
  ordered_json j;
  j["V"] = r.feasible ? ordered_json(r.V) : ordered_json(nullptr);
  j["V_exact"] = r.feasible ? ordered_json(r.V_exact) : ordered_json(nullptr);
  j["feasible"] = r.feasible;
  j["status"] = std::string(status_name(r.status));
  j["condition"] = r.feasible || r.condition.empty() ? ordered_json(nullptr) : ordered_json(r.condition);
  if (has_binding)
    j["binding"] = {{"leg", r.binding.leg + 1},
                    {"joint", joint_name(r.binding.joint)},
                    {"condition", std::string(condition_name(r.binding.condition))},
                    {"phase", r.binding.phase}};
  else
    j["binding"] = nullptr;
  j["mode"] = mode_name(model.design.solver.mode);
  j["kappa"] = kappa_name(model.design.solver.kappa);
  j["seconds"] = seconds;
  if (r.feasible)
    j["margins"] = {{"speed", json_margins(r.speed_margin, "rad/s", "no-load speed w0 minus |q'|, at V_exact (5.5)")},
                    {"torque", json_margins(r.torque_margin, "N m", "torque slack to the nearest drive limit, at V_exact (5.6)")}};
  else
    j["margins"] = nullptr;
  j["units"] = {{"V", "m/s"}, {"V_exact", "m/s"}, {"seconds", "s"}};  // last: the values come first
  std::printf("%s\n", j.dump().c_str());
}

void print_human(const SpeedOptions& o, const Model& model, const SpeedResult& r, double seconds) {
  std::printf("job        %s\n", o.job.c_str());
  if (r.feasible) {
    std::printf("V          %.6g m/s\n", r.V);
    if (std::isfinite(r.V_exact)) std::printf("V_exact    %.10g m/s\n", r.V_exact);
    else std::printf("V_exact    -  (scan mode)\n");
  } else {
    std::printf("V          -  (gait infeasible)\n");
  }
  std::printf("status     %s\n", std::string(status_name(r.status)).c_str());
  if (!r.feasible && !r.condition.empty()) std::printf("condition  %s\n", r.condition.c_str());
  if (r.binding.leg >= 0 && r.binding.condition != LimitCondition::None)
    std::printf("binding    leg %d, %s, %s, at t/T = %.4g\n", r.binding.leg + 1, joint_name(r.binding.joint),
                std::string(condition_name(r.binding.condition)).c_str(), r.binding.phase);
  std::printf("mode       %s (kappa %s, dv %.6g m/s, %d samples)\n", mode_name(model.design.solver.mode),
              kappa_name(model.design.solver.kappa), model.design.solver.dv, model.design.solver.samples);
  std::printf("time       %.3g s\n", seconds);
}

void run_speed(const SpeedOptions& o) {
  const Job job = load_job(o.job, o.sets);
  const auto t0 = std::chrono::steady_clock::now();
  const Model model = make_model(job.design);
  const SpeedResult r = max_speed(model);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (o.json) print_json(model, r, seconds);
  else print_human(o, model, r, seconds);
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
