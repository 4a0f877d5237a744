// pipewalker/sweep/scenarios.hpp — the job's [scenarios] as a list, and the order of "worst".
//
// A design in scenario j is the design with scenario j's keys set (after the design's own values:
// the keys are disjoint, io/scenario_readers.hpp). Its V, V_exact, status and binding limit are
// those of its worst scenario, in this order (`worse`):
//   1. a scenario where the design cannot walk (feasible = 0: a gait condition broken) is worse
//      than any where it can; among those, the first (lowest index) is the worst;
//   2. among feasible scenarios, a smaller V_exact is worse; where V_exact is not a number
//      (scan mode) or equal, a smaller V;
//   3. ties: the lowest index.
// So V_exact is the minimum of the scenarios' V_exact (V the minimum of their V: every scenario
// has the job's solver.dv) whenever the design walks in all of them. V_exact_mean is the mean of
// the scenarios' V_exact, summed in scenario order, NaN unless every scenario is feasible with a
// V_exact (exact mode). Without [scenarios] a design has one scenario, itself: worst 0, V_exact_mean
// = V_exact.
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/speed_limit.hpp"
#include "io/sweep_fields.hpp"
#include "io/sweep_meta.hpp"
#include "job/job.hpp"
#include "sweep/design_points.hpp"

namespace pw {

struct ScenarioSet {
  // (k, m): scenario j sets keys[c] to value(j, c), in key order. Empty (no [scenarios]): one
  // scenario, the design as it is.
  PointSet points;

  bool present() const { return points.rank() > 0; }
  std::size_t count() const { return present() ? std::size_t(points.size()) : 1; }
  // The design in scenario j (0 <= j < count()).
  Design apply(const Design& design, std::size_t j) const {
    Design d = design;
    if (present()) points.apply(d, j);
    return d;
  }
  // Each key's value per scenario, over the dimension `scenario` (for files and Python).
  std::vector<CoordinateVariable> variables() const;
  // "pipe.inclination = 1.5708, pipe.roll = 0" for scenario j ("" without [scenarios]).
  std::string describe(std::size_t j) const;
};

// The scenarios of a job's [scenarios]: the grid of its axes (C order, last fastest, the zipped
// keys one more dimension after them) or its points; empty without the table.
ScenarioSet scenario_set(const Job& job);

// What the order of "worst" looks at in one scenario, as a sweep records it (record_result):
// V_exact NaN where infeasible or not a number, V NaN where infeasible.
struct ScenarioRank {
  bool feasible = false;
  double V_exact = std::nan("");
  double V = std::nan("");
};
ScenarioRank rank_of(const SpeedResult& result);
ScenarioRank rank_of(const SweepColumns& columns, std::size_t row);
// Whether scenario a is worse than scenario b (rules 1 and 2 above; not for ties).
bool worse(const ScenarioRank& a, const ScenarioRank& b);

// The worst of `k` scenarios (rank_at(j) for j = 0..k-1), the lowest index among equals.
template <class RankAt>
std::size_t worst_of(std::size_t k, RankAt&& rank_at) {
  std::size_t w = 0;
  ScenarioRank wr = rank_at(std::size_t{0});
  for (std::size_t j = 1; j < k; ++j)
    if (const ScenarioRank r = rank_at(j); worse(r, wr)) w = j, wr = r;
  return w;
}
// The mean V_exact of `k` scenarios, summed in order (NaN unless all feasible with a V_exact).
template <class RankAt>
double mean_V_exact(std::size_t k, RankAt&& rank_at) {
  double sum = 0.0;
  for (std::size_t j = 0; j < k; ++j) {
    const ScenarioRank r = rank_at(j);
    if (!r.feasible || std::isnan(r.V_exact)) return std::nan("");
    sum += r.V_exact;
  }
  return sum / double(k);
}

// Row `row` of `out` from one design's k scenario rows [first, first + k) of `per_scenario` (as
// record_result wrote them): the worst row's fields, V_exact_mean and worst_scenario, and, when
// `out` stores scenarios (out.scenarios == k), every scenario's V_exact.
void combine_scenarios(const SweepColumns& per_scenario, std::size_t first, std::size_t k, SweepColumns& out,
                       std::size_t row);

// One design in every scenario with what `options` asks (margins, the words of a broken gait
// condition): each scenario's full result in order, the worst (as combine_scenarios picks it) and
// the mean V_exact.
struct ScenarioRun {
  std::vector<SpeedResult> results;  // (k)
  std::size_t worst = 0;
  double V_exact_mean = std::nan("");
  const SpeedResult& worst_result() const { return results[worst]; }
};
// The worst and the mean from the results already in run.results.
void rank_scenarios(ScenarioRun& run);

}  // namespace pw
