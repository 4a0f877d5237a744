// speed_json: the object `pipewalker speed --json` prints (app/).
#include <array>
#include <chrono>
#include <string>

#include "app/speed.hpp"
#include "core/drive_limits.hpp"

#include <nlohmann/json.hpp>

namespace pw::app {
namespace {

// Per-joint margins at V_exact as a named object: legs 1..8, each with its hip and knee value.
nlohmann::ordered_json json_margins(const std::array<std::array<double, 2>, kLegs>& m, const char* units,
                                    const char* description) {
  nlohmann::ordered_json legs = nlohmann::ordered_json::array();
  for (int i = 0; i < kLegs; ++i)
    legs.push_back({{"leg", i + 1}, {std::string(joint_name(0)), m[i][0]}, {std::string(joint_name(1)), m[i][1]}});
  return {{"units", units}, {"description", description}, {"legs", std::move(legs)}};
}


}  // namespace

SpeedRun speed_job(const Job& job) {
  const auto t0 = std::chrono::steady_clock::now();
  SpeedRun run{make_model(job.design), {}, 0.0};
  run.result = max_speed(run.model);
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

nlohmann::ordered_json binding_json(const BindingLimit& b) {
  if (!b.named()) return nullptr;
  return {{"leg", b.leg + 1},
          {"joint", std::string(joint_name(b.joint))},
          {"condition", std::string(word(b.condition))},
          {"phase", b.phase}};
}

// One JSON object (nlohmann-json: numbers in their shortest round-trip form, NaN as null).
std::string speed_json(const Model& model, const SpeedResult& r, double seconds) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["V"] = r.feasible ? ordered_json(r.V) : ordered_json(nullptr);
  j["V_exact"] = r.feasible ? ordered_json(r.V_exact) : ordered_json(nullptr);
  j["feasible"] = r.feasible;
  j["status"] = std::string(word(r.status));
  j["condition"] = r.feasible || r.condition.empty() ? ordered_json(nullptr) : ordered_json(r.condition);
  j["binding"] = binding_json(r.binding);
  j["mode"] = std::string(word(model.design.solver.mode));
  j["kappa"] = std::string(word(model.design.solver.kappa));
  j["seconds"] = seconds;
  if (r.feasible)
    j["margins"] = {{"speed", json_margins(r.speed_margin, "rad/s", "no-load speed w0 minus |q'|, at V_exact (5.5)")},
                    {"torque", json_margins(r.torque_margin, "N m", "torque slack to the nearest drive limit, at V_exact (5.6)")}};
  else
    j["margins"] = nullptr;
  j["units"] = {{"V", "m/s"}, {"V_exact", "m/s"}, {"seconds", "s"}};  // last: the values come first
  return j.dump() + "\n";
}

}  // namespace pw::app
