// speed_json: the object `pipewalker speed --json` prints (app/).
#include <array>
#include <chrono>
#include <string>

#include "app/speed.hpp"
#include "core/drive_limits.hpp"
#include "sweep/evaluate.hpp"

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
  SpeedRun run;
  run.scenario_set = scenario_set(job);
  if (!run.scenario_set.present()) {
    run.model = make_model(job.design);
    run.result = max_speed(run.model);
    run.V_exact_mean = run.result.feasible && std::isfinite(run.result.V_exact) ? run.result.V_exact : std::nan("");
  } else {  // every scenario on the sweep's evaluator, by index; the worst as a sweep picks it
    Evaluator ev(0, run.scenario_set);
    ScenarioRun s = ev.run_scenarios(job.design, SpeedOptions{});
    run.worst_scenario = s.worst;
    run.V_exact_mean = s.V_exact_mean;
    run.model = make_model(run.scenario_set.apply(job.design, s.worst));
    run.result = s.worst_result();
    run.scenarios = std::move(s.results);
  }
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

namespace {

// V, V_exact, feasible, status, condition, binding of one result.
void result_json(nlohmann::ordered_json& j, const SpeedResult& r) {
  using nlohmann::ordered_json;
  j["V"] = r.feasible ? ordered_json(r.V) : ordered_json(nullptr);
  j["V_exact"] = r.feasible ? ordered_json(r.V_exact) : ordered_json(nullptr);
  j["feasible"] = r.feasible;
  j["status"] = std::string(word(r.status));
  j["condition"] = r.feasible || r.condition.empty() ? ordered_json(nullptr) : ordered_json(r.condition);
  j["binding"] = binding_json(r.binding);
}

nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

// Everything but the units.
nlohmann::ordered_json speed_object(const Model& model, const SpeedResult& r, double seconds) {
  using nlohmann::ordered_json;
  ordered_json j;
  result_json(j, r);
  j["mode"] = std::string(word(model.design.solver.mode));
  j["kappa"] = std::string(word(model.design.solver.kappa));
  j["seconds"] = seconds;
  if (r.feasible)
    j["margins"] = {{"speed", json_margins(r.speed_margin, "rad/s", "no-load speed w0 minus |q'|, at V_exact (5.5)")},
                    {"torque", json_margins(r.torque_margin, "N m", "torque slack to the nearest drive limit, at V_exact (5.6)")}};
  else
    j["margins"] = nullptr;
  return j;
}

}  // namespace

// One JSON object (nlohmann-json: numbers in their shortest round-trip form, NaN as null).
std::string speed_json(const Model& model, const SpeedResult& r, double seconds) {
  nlohmann::ordered_json j = speed_object(model, r, seconds);
  j["units"] = {{"V", "m/s"}, {"V_exact", "m/s"}, {"seconds", "s"}};  // last: the values come first
  return j.dump() + "\n";
}

std::string speed_json(const SpeedRun& run) {
  if (!run.scenario_set.present()) return speed_json(run.model, run.result, run.seconds);
  using nlohmann::ordered_json;
  ordered_json j = speed_object(run.model, run.result, run.seconds);
  j["V_exact_mean"] = number_or_null(run.V_exact_mean);
  j["worst_scenario"] = run.worst_scenario;
  const PointSet& p = run.scenario_set.points;
  ordered_json list = ordered_json::array();
  for (std::size_t s = 0; s < run.scenarios.size(); ++s) {
    ordered_json e;
    e["scenario"] = s;
    ordered_json point = ordered_json::object();
    for (std::size_t c = 0; c < p.rank(); ++c) point[p.keys[c]] = p.value(s, c);
    e["point"] = std::move(point);
    result_json(e, run.scenarios[s]);
    list.push_back(std::move(e));
  }
  j["scenarios"] = std::move(list);
  ordered_json units = {{"V", "m/s"}, {"V_exact", "m/s"}, {"V_exact_mean", "m/s"}, {"seconds", "s"}};
  for (std::size_t c = 0; c < p.rank(); ++c) units[p.keys[c]] = std::string(p.specs[c]->unit);
  j["units"] = std::move(units);  // last: the values come first
  return j.dump() + "\n";
}

}  // namespace pw::app
