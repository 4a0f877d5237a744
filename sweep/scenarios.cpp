// pipewalker/sweep/scenarios.cpp — see sweep/scenarios.hpp.
#include "sweep/scenarios.hpp"

#include <cstdio>
#include <cstdlib>

#include "sweep/grid.hpp"

namespace pw {
namespace {

// Shortest text that reads back as v.
std::string num(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

}  // namespace

std::vector<CoordinateVariable> ScenarioSet::variables() const {
  std::vector<CoordinateVariable> out;
  for (std::size_t c = 0; c < points.rank(); ++c) {
    CoordinateVariable v{points.keys[c], "scenario", std::vector<double>(points.size())};
    for (std::uint64_t j = 0; j < points.size(); ++j) v.values[j] = points.value(j, c);
    out.push_back(std::move(v));
  }
  return out;
}

std::string ScenarioSet::describe(std::size_t j) const {
  std::string s;
  for (std::size_t c = 0; c < points.rank(); ++c) s += (c ? ", " : "") + points.keys[c] + " = " + num(points.value(j, c));
  return s;
}

ScenarioSet scenario_set(const Job& job) {
  ScenarioSet s;
  const SweepSpec& spec = job.scenarios.set;
  if (!job.scenarios.present || !spec.present()) return s;
  if (spec.points) {  // a list: the rows as read
    s.points.keys = spec.points->keys;
    for (const auto& k : s.points.keys) s.points.specs.push_back(find_parameter(k));
    s.points.values = spec.points->values;
    return s;
  }
  // A grid: each scenario's values read back from a design the grid point was applied to (the
  // grid's own order and values, zipped keys included).
  const SweepGrid grid(spec);
  for (const auto& a : grid.axes())
    if (a.spec) s.points.keys.push_back(a.key), s.points.specs.push_back(a.spec);
  for (const auto& z : grid.zipped()) s.points.keys.push_back(z.key), s.points.specs.push_back(z.spec);
  const std::size_t m = s.points.keys.size();
  s.points.values.resize(std::size_t(grid.size()) * m);
  Design d;
  for (std::uint64_t j = 0; j < grid.size(); ++j) {
    grid.apply(d, j);
    for (std::size_t c = 0; c < m; ++c) s.points.values[j * m + c] = s.points.specs[c]->get(d);
  }
  return s;
}

ScenarioRank rank_of(const SpeedResult& r) {
  ScenarioRank k;
  k.feasible = r.feasible;
  if (r.feasible) {
    k.V = r.V;
    if (std::isfinite(r.V_exact)) k.V_exact = r.V_exact;
  }
  return k;
}

ScenarioRank rank_of(const SweepColumns& c, std::size_t row) {
  return {c.feasible[row] != 0, c.V_exact[row], c.V[row]};
}

bool worse(const ScenarioRank& a, const ScenarioRank& b) {
  if (a.feasible != b.feasible) return !a.feasible;  // 1: cannot walk is worse
  if (!a.feasible) return false;                      //    both: the first stays
  if (!std::isnan(a.V_exact) && !std::isnan(b.V_exact) && a.V_exact != b.V_exact) return a.V_exact < b.V_exact;  // 2
  return a.V < b.V;
}

void combine_scenarios(const SweepColumns& per, std::size_t first, std::size_t k, SweepColumns& out, std::size_t row) {
  const auto rank_at = [&](std::size_t j) { return rank_of(per, first + j); };
  const std::size_t w = worst_of(k, rank_at);
#define PW_X(name, ...) out.name[row] = per.name[first + w];
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  out.V_exact_mean[row] = mean_V_exact(k, rank_at);
  out.worst_scenario[row] = static_cast<std::int32_t>(w);
  if (out.scenarios == k)
    for (std::size_t j = 0; j < k; ++j) out.V_exact_scenario[row * k + j] = per.V_exact[first + j];
}

void rank_scenarios(ScenarioRun& run) {
  const auto rank_at = [&](std::size_t j) { return rank_of(run.results[j]); };
  run.worst = worst_of(run.results.size(), rank_at);
  run.V_exact_mean = mean_V_exact(run.results.size(), rank_at);
}

}  // namespace pw
