// pipewalker/io/scenario_readers.cpp — [scenarios] read and checked; see io/scenario_readers.hpp.
#include "io/scenario_readers.hpp"

#include "core/parameters.hpp"
#include "core/speed_limit.hpp"

namespace pw {
namespace key_read {
namespace {

// Where each element's key was given: ("pipe.roll", "FILE:LINE:COL: scenarios.axes[1] (pipe.roll)").
std::vector<std::pair<std::string, std::string>> key_places(const Context& c, const toml::node& n) {
  std::vector<std::pair<std::string, std::string>> out;
  const auto* arr = n.as_array();
  if (!arr) return out;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    const auto* t = (*arr)[i].as_table();
    const toml::node* k = t ? t->get("key") : nullptr;
    if (!k || !k->is_string()) continue;
    const std::string key = std::string(**k->as_string());
    out.emplace_back(key, c.where(k->source(), c.key + "[" + std::to_string(i) + "] (" + key + ")"));
  }
  return out;
}

}  // namespace

void read(const Context& c, const toml::node& n, ScenarioSpec& s, rule::ScenarioAxes) {
  if (const auto* arr = n.as_array())
    for (std::size_t i = 0; i < arr->size(); ++i)
      if (const auto* t = (*arr)[i].as_table(); t && (t->contains("lower") || t->contains("upper")))
        c.fail((*arr)[i], c.key + "[" + std::to_string(i) + "]",
               "a scenario axis lists its values: { key = ..., values = [...] } or { key = ..., from, to, step } "
               "({ key, lower, upper } bounds a sampled [sweep] axis)");
  read(c, n, s.set, rule::SweepAxes{});
  s.axes_where = key_places(c, n);
}

void read(const Context& c, const toml::node& n, ScenarioSpec& s, rule::ScenarioZip) {
  read(c, n, s.set, rule::Zip{});
  s.zip_where = key_places(c, n);
}

void read(const Context& c, const toml::node& n, ScenarioSpec& s, rule::ScenarioPoints) {
  read(c, n, s.set, rule::Points{});
  s.points_where.clear();
  for (const auto& k : s.set.points->keys) s.points_where.emplace_back(k, s.set.points_where + " (" + k + ")");
}

}  // namespace key_read

namespace {

std::string trimmed_key(const std::string& override_text) {
  std::string k = override_text.substr(0, override_text.find('='));
  const auto b = k.find_first_not_of(" \t"), e = k.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : k.substr(b, e - b + 1);
}

// Every key the job's studies vary, with the table that varies it: a scenario key may be none of
// them. (A study table added to the job adds its varied keys here.)
std::vector<std::pair<std::string, std::string>> varied_by_study(const Job& job) {
  std::vector<std::pair<std::string, std::string>> v;
  for (const auto& a : job.sweep.axes) v.emplace_back(a.key, "a [sweep] axis");
  for (const auto& z : job.sweep.zip) v.emplace_back(z.key, "a zipped [sweep] axis");
  for (const auto& b : job.sweep.bounded) v.emplace_back(b.key, "a sampled [sweep] axis");
  if (job.sweep.points)
    for (const auto& k : job.sweep.points->keys) v.emplace_back(k, "a column of the [sweep] points");
  if (job.optimize.present)
    for (const auto& o : job.optimize.variables) v.emplace_back(o.key, "an [optimize] variable");
  if (job.sensitivity.present)
    for (const auto& p : job.sensitivity.parameters) v.emplace_back(p.key, "a [sensitivity] parameter");
  return v;
}

}  // namespace

void check_scenarios(const Job& job) {
  const ScenarioSpec& sc = job.scenarios;
  if (!sc.present) return;
  const SweepSpec& s = sc.set;
  if (!s.present())
    throw InputError(job.path + ": [scenarios]: expected axes = [{ key = ..., values = [...] }, ...], zip = [...] or "
                     "points = ... (the conditions every design is evaluated in)");
  if (s.points && (!s.axes.empty() || !s.zip.empty()))
    throw InputError(s.points_where + ": points list whole scenarios; they cannot be combined with axes or zip");
  for (std::size_t i = 0; i < s.zip.size(); ++i)
    for (const auto& a : s.axes)
      if (keys_overlap(s.zip[i].key, a.key))
        throw InputError(sc.zip_where.at(i).second + ": zipped '" + s.zip[i].key + "' overlaps scenario axis '" + a.key +
                         "' (each key at most once)");
  // How many: the grid's product (zip one more dimension), or the points.
  std::uint64_t count = 1;
  if (s.points) count = s.points->size();
  for (std::size_t i = 0; i < s.axes.size(); ++i) {
    const std::uint64_t len = s.axes[i].values.size();
    if (count > kMaxScenarios / len)
      throw InputError(sc.axes_where.at(i).second + ": more than 10^6 scenarios");
    count *= len;
  }
  if (!s.zip.empty() && count > kMaxScenarios / s.zip[0].values.size())
    throw InputError(sc.zip_where.at(0).second + ": more than 10^6 scenarios");

  std::vector<std::pair<std::string, std::string>> where = sc.axes_where;
  where.insert(where.end(), sc.zip_where.begin(), sc.zip_where.end());
  if (s.points) where.insert(where.end(), sc.points_where.begin(), sc.points_where.end());
  const auto varied = varied_by_study(job);
  for (const auto& [key, at] : where) {
    if (key.rfind("solver.", 0) == 0)
      throw InputError(at + ": '" + key + "' is a solver setting, not an operating condition (V is found the same way "
                       "in every scenario; set it for the job instead)");
    for (const auto& [v, what] : varied)
      if (keys_overlap(key, v))
        throw InputError(at + ": '" + key + "' is also " + what + (v == key ? "" : " ('" + v + "')") +
                         ": a key is either varied by the study or a scenario key, not both");
    for (const auto& o : job.overrides)
      if (const std::string k = trimmed_key(o); keys_overlap(k, key))
        throw InputError("--set " + k + ": '" + key + "' is a [scenarios] key (" + at +
                         "): every scenario sets its own value, so the --set would be ignored");
  }
  // Solver settings that depend on a scenario key (the safety interval: gait.s, gait.tau_ratio).
  auto check = [&](const std::string& key, double v, const std::string& at) {
    if (key != "gait.s" && key != "gait.tau_ratio") return;
    Design d = job.design;
    find_parameter(key)->set(d, v);
    if (auto p = check_solver_settings(d)) throw InputError(at + " = " + std::to_string(v) + ": " + p->key + ": " + p->why);
  };
  for (std::size_t i = 0; i < s.axes.size(); ++i)
    for (double v : s.axes[i].values) check(s.axes[i].key, v, sc.axes_where.at(i).second);
  for (std::size_t i = 0; i < s.zip.size(); ++i)
    for (double v : s.zip[i].values) check(s.zip[i].key, v, sc.zip_where.at(i).second);
  if (s.points)
    for (std::size_t r = 0; r < s.points->size(); ++r)
      for (std::size_t k = 0; k < s.points->keys.size(); ++k)
        check(s.points->keys[k], s.points->values[r * s.points->keys.size() + k], sc.points_where.at(k).second);
}

}  // namespace pw
