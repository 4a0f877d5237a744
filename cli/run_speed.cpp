// speed_json: the object `pipewalker speed --json` prints (cli/runs.hpp).
#include <array>
#include <chrono>
#include <string>

#include "cli/json.hpp"
#include "cli/runs.hpp"
#include "core/drive_limits.hpp"

namespace pw::cli {
namespace {

// %.17g so that values round-trip; null for NaN/inf (JSON has neither).

std::string json_margins(const std::array<std::array<double, 2>, kLegs>& m) {
  std::string out = "[";
  for (int i = 0; i < kLegs; ++i)
    out += (i ? ", [" : "[") + json_number(m[i][0]) + ", " + json_number(m[i][1]) + "]";
  return out + "]";
}

const char* joint_name(int joint) { return joint == 0 ? "hip" : "knee"; }
const char* kappa_name(KappaRule k) { return k == KappaRule::Quarter ? "quarter" : "minmax"; }
const char* mode_name(SpeedMode m) { return m == SpeedMode::Exact ? "exact" : "scan"; }

}  // namespace

SpeedRun speed_job(const Job& job) {
  const auto t0 = std::chrono::steady_clock::now();
  SpeedRun run{make_model(job.design), {}, 0.0};
  run.result = max_speed(run.model);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

std::string speed_json(const Model& model, const SpeedResult& r, double seconds) {
  const bool has_binding = r.binding.leg >= 0 && r.binding.condition != LimitCondition::None;
  std::string s = "{";
  s += "\"V\": " + (r.feasible ? json_number(r.V) : std::string("null"));
  s += ", \"V_exact\": " + (r.feasible ? json_number(r.V_exact) : std::string("null"));
  s += ", \"feasible\": " + std::string(r.feasible ? "true" : "false");
  s += ", \"status\": " + json_string(status_name(r.status));
  s += ", \"condition\": " + (r.feasible || r.condition.empty() ? std::string("null") : json_string(r.condition));
  if (has_binding) {
    s += ", \"binding\": {\"leg\": " + std::to_string(r.binding.leg + 1) +
         ", \"joint\": " + json_string(joint_name(r.binding.joint)) +
         ", \"condition\": " + json_string(condition_name(r.binding.condition)) +
         ", \"phase\": " + json_number(r.binding.phase) + "}";
  } else {
    s += ", \"binding\": null";
  }
  s += ", \"mode\": " + json_string(mode_name(model.design.solver.mode));
  s += ", \"kappa\": " + json_string(kappa_name(model.design.solver.kappa));
  s += ", \"seconds\": " + json_number(seconds);
  if (r.feasible)
    s += ", \"margins\": {\"speed\": " + json_margins(r.speed_margin) + ", \"torque\": " + json_margins(r.torque_margin) + "}";
  else
    s += ", \"margins\": null";
  s += "}\n";
  return s;
}


}  // namespace pw::cli
