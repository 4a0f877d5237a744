// [scenarios] (sweep/scenarios.hpp, sweep/evaluate.hpp): the scenario list in the grid's order;
// the order of "worst"; a sweep over scenarios equal bit for bit to one sweep per scenario and the
// worst of them (the minimum V_exact); the same bits for any thread count, from a design list and
// one design at a time; each design's step stored in its worst scenario.
#include "sweep/scenarios.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "tests/support/temp_dir.hpp"
#include "io/job.hpp"
#include "io/sweep_file.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/grid.hpp"
#include "sweep/run.hpp"

#include "tests/support/same_bits.hpp"

namespace pw {
namespace {

using pw_test::same_bits;

namespace fs = std::filesystem;

// Shortest text reading back as v (the per-scenario jobs write the scenario values so).
std::string num(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

using pw_test::TempDir;  // tests/support/temp_dir.hpp

// A grid where designs walk in some scenarios and not in others (long second links reach the
// smaller pipe's clearance; vertical pipes load the drives differently), and a binding limit that
// moves between scenarios.
const char* kSweep = R"(
[sweep]
axes = [ { key = "robot.l2", values = [0.13, 0.19, 0.25] },
         { key = "gait.s", from = 0.02, to = 0.46, step = 0.04 },
         { key = "gait.x2", values = [0.15, 0.05, -0.05, -0.15] } ]
)";
const char* kScenarios = R"(
[scenarios]
axes = [ { key = "pipe.inclination", values = [0.0, 1.5707963267948966] },
         { key = "pipe.radius", values = [0.33, 0.4] } ]
)";

SweepFileContents sweep_to(const Job& job, const std::string& out, int threads) {
  SweepOptions opt;
  opt.output = out;
  opt.threads = threads;
  opt.quiet = true;
  opt.force = true;
  const SweepSummary s = run_sweep(job, opt);
  EXPECT_FALSE(s.interrupted);
  return read_sweep_file(out);
}

TEST(ScenarioSet, IsTheGridInCOrderOrThePointsInOrder) {
  const Job grid = parse_job(R"(
[scenarios]
axes = [ { key = "pipe.roll", values = [0.0, 0.5] }, { key = "pipe.inclination", from = 0.0, to = 1.0, step = 0.5 } ]
zip = [ { key = "env.mu", values = [0.3, 0.5] }, { key = "mass.m", values = [10, 12] } ]
)", "grid.toml");
  const ScenarioSet s = scenario_set(grid);
  ASSERT_TRUE(s.present());
  EXPECT_EQ(s.points.keys, (std::vector<std::string>{"pipe.roll", "pipe.inclination", "env.mu", "mass.m"}));
  ASSERT_EQ(s.count(), 2u * 3u * 2u);
  // Last dimension (the zip) fastest: scenario 7 = roll 0.5, inclination 0, zip entry 1.
  EXPECT_EQ(s.points.value(7, 0), 0.5);
  EXPECT_EQ(s.points.value(7, 1), 0.0);
  EXPECT_EQ(s.points.value(7, 2), 0.5);
  EXPECT_EQ(s.points.value(7, 3), 12.0);
  EXPECT_EQ(s.points.value(3, 1), 0.5);
  EXPECT_EQ(s.describe(7), "pipe.roll = 0.5, pipe.inclination = 0, env.mu = 0.5, mass.m = 12");
  const Design d = s.apply(grid.design, 7);
  EXPECT_EQ(d.roll, 0.5);
  EXPECT_EQ(d.mu, 0.5);

  const Job points = parse_job("[scenarios]\npoints = [ { pipe.radius = 0.35 }, { pipe.radius = 0.4 }, { pipe.radius = 0.37 } ]\n",
                               "points.toml");
  const ScenarioSet p = scenario_set(points);
  ASSERT_EQ(p.count(), 3u);
  EXPECT_EQ(p.points.value(2, 0), 0.37);
  const ScenarioSet none = scenario_set(parse_job("", "none.toml"));
  EXPECT_FALSE(none.present());
  EXPECT_EQ(none.count(), 1u);
}

TEST(ScenarioOrder, InfeasibleFirstThenSmallestVExactThenLowestIndex) {
  const double nan = std::nan("");
  const ScenarioRank walks{true, 0.08, 0.08}, slower{true, 0.05, 0.05}, cannot{false, nan, nan};
  EXPECT_TRUE(worse(cannot, walks));
  EXPECT_FALSE(worse(walks, cannot));
  EXPECT_TRUE(worse(slower, walks));
  EXPECT_FALSE(worse(walks, slower));
  EXPECT_FALSE(worse(cannot, cannot));  // the first infeasible one stays
  EXPECT_FALSE(worse(slower, slower));
  const ScenarioRank scan_a{true, nan, 0.07}, scan_b{true, nan, 0.06};  // scan mode: V decides
  EXPECT_TRUE(worse(scan_b, scan_a));
  const ScenarioRank below{true, 0.0004, 0.0}, at_rest{true, 0.0, 0.0};  // V ties: V_exact decides
  EXPECT_TRUE(worse(at_rest, below));

  const std::vector<ScenarioRank> r = {walks, slower, walks, slower, cannot, cannot};
  EXPECT_EQ(worst_of(4, [&](std::size_t j) { return r[j]; }), 1u);  // ties: the lowest index
  EXPECT_EQ(worst_of(6, [&](std::size_t j) { return r[j]; }), 4u);
  EXPECT_EQ(mean_V_exact(4, [&](std::size_t j) { return r[j]; }), (((0.08 + 0.05) + 0.08) + 0.05) / 4);
  EXPECT_TRUE(std::isnan(mean_V_exact(5, [&](std::size_t j) { return r[j]; })));
}

// The issue's test: one sweep per scenario (the scenario's values set in the job), then the worst
// of them, against the sweep over the scenarios: every field equal bit for bit.
TEST(ScenarioSweep, EqualsTheWorstOfOneSweepPerScenario) {
  TempDir dir("pw_scen_");
  const Job job = parse_job(std::string(kSweep) + kScenarios, "scenarios.toml");
  const ScenarioSet sc = scenario_set(job);
  const std::size_t k = sc.count();
  ASSERT_EQ(k, 4u);
  const SweepFileContents all = sweep_to(job, dir.file("all.h5"), 2);
  const SweepColumns& c = all.columns;
  ASSERT_EQ(c.scenarios, k);
  ASSERT_EQ(all.scenarios.size(), 2u);
  EXPECT_EQ(all.scenarios[0].key, "pipe.inclination");
  EXPECT_EQ(all.scenarios[1].values, (std::vector<double>{0.33, 0.4, 0.33, 0.4}));

  std::vector<SweepColumns> one(k);
  for (std::size_t j = 0; j < k; ++j) {
    std::string text = kSweep;
    text = "pipe.inclination = " + num(sc.points.value(j, 0)) + "\npipe.radius = " + num(sc.points.value(j, 1)) + "\n" + text;
    one[j] = sweep_to(parse_job(text, "scenario-" + std::to_string(j) + ".toml"), dir.file("s" + std::to_string(j) + ".h5"), 1).columns;
    ASSERT_EQ(one[j].size(), c.size());
    EXPECT_EQ(one[j].scenarios, 0u);
  }
  const std::size_t n = c.size();
  SweepColumns want;
  want.scenarios = k;
  want.resize(n);
  int mixed = 0;  // designs that walk in some scenarios only
  std::set<int> worst_seen;
  for (std::size_t i = 0; i < n; ++i) {
    // The worst by hand: any infeasible (the first), else the minimum V_exact (the first).
    std::size_t w = k;
    for (std::size_t j = 0; j < k && w == k; ++j)
      if (!one[j].feasible[i]) w = j;
    int walks = 0;
    for (std::size_t j = 0; j < k; ++j) walks += one[j].feasible[i];
    mixed += walks > 0 && walks < int(k);
    double mean = 0;
    if (w == k) {
      w = 0;
      for (std::size_t j = 1; j < k; ++j)
        if (one[j].V_exact[i] < one[w].V_exact[i]) w = j;
      for (std::size_t j = 0; j < k; ++j) mean += one[j].V_exact[i];
      mean /= double(k);
      double min_v = one[0].V[i];
      for (std::size_t j = 1; j < k; ++j) min_v = std::min(min_v, one[j].V[i]);
      EXPECT_EQ(c.V[i], min_v) << i;  // V is the minimum of the scenarios' V
    } else {
      mean = std::nan("");
    }
    worst_seen.insert(int(w));
#define PW_X(name, ...) want.name[i] = one[w].name[i];
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
    want.V_exact_mean[i] = mean;
    want.worst_scenario[i] = std::int32_t(w);
    for (std::size_t j = 0; j < k; ++j) want.V_exact_scenario[i * k + j] = one[j].V_exact[i];
  }
  EXPECT_GT(mixed, 5);
  EXPECT_GE(worst_seen.size(), 3u) << "the test needs designs whose worst scenario differs";
#define PW_X(name, ...) EXPECT_TRUE(same_bits(c.name, want.name)) << #name;
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  EXPECT_TRUE(same_bits(c.V_exact_scenario, want.V_exact_scenario));
}

TEST(ScenarioSweep, SameBitsForAnyThreadCountAsAListAndOneByOne) {
  TempDir dir("pw_scen_");
  const Job job = parse_job(std::string(kSweep) + kScenarios, "scenarios.toml");
  const SweepFileContents a = sweep_to(job, dir.file("j1.h5"), 1);
  for (int threads : {2, 3}) {
    const SweepFileContents b = sweep_to(job, dir.file("j" + std::to_string(threads) + ".h5"), threads);
#define PW_X(name, ...) EXPECT_TRUE(same_bits(a.columns.name, b.columns.name)) << #name << " -j" << threads;
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
    EXPECT_TRUE(same_bits(a.columns.V_exact_scenario, b.columns.V_exact_scenario));
  }
  // The same designs as a list (speed_many's loop) and one at a time (evaluate_design).
  const SweepGrid grid(job.sweep);
  std::vector<std::string> keys;
  for (const auto& ax : grid.axes()) keys.push_back(ax.key);
  std::vector<std::vector<double>> columns(grid.rank());
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    const auto idx = grid.unravel(i);
    for (std::size_t d = 0; d < grid.rank(); ++d) columns[d].push_back(grid.axes()[d].values[idx[d]]);
  }
  SweepColumns list;
  ASSERT_TRUE(evaluate_design_list(job, points_from_columns(keys, columns), 2, list));
  const ScenarioSet sc = scenario_set(job);
  SweepColumns single;
  single.scenarios = sc.count();
  single.resize(grid.size());
  SpeedWorkspace ws;
  for (std::uint64_t i = 0; i < grid.size(); ++i) ASSERT_TRUE(evaluate_design(design_at(job.design, grid, i), sc, ws, single, i));
#define PW_X(name, ...)                                                       \
  EXPECT_TRUE(same_bits(a.columns.name, list.name)) << #name << " (list)";    \
  EXPECT_TRUE(same_bits(a.columns.name, single.name)) << #name << " (one by one)";
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  EXPECT_TRUE(same_bits(a.columns.V_exact_scenario, list.V_exact_scenario));
  EXPECT_TRUE(same_bits(a.columns.V_exact_scenario, single.V_exact_scenario));
  EXPECT_EQ(check_columns(list, 10.0), std::nullopt);
}

TEST(ScenarioSweep, ADesignListMayNotVaryAScenarioKey) {
  const Job job = parse_job(kScenarios, "scenarios.toml");
  SweepColumns c;
  try {
    evaluate_design_list(job, points_from_columns({"pipe.radius"}, {{0.35}}), 1, c);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'pipe.radius' is a [scenarios] key"), std::string::npos) << e.what();
  }
}

TEST(ScenarioSweep, WithoutScenariosEachDesignIsItsOwnWorst) {
  TempDir dir("pw_scen_");
  const SweepFileContents f = sweep_to(parse_job(kSweep, "plain.toml"), dir.file("plain.h5"), 2);
  EXPECT_EQ(f.columns.scenarios, 0u);
  EXPECT_TRUE(f.scenarios.empty());
  EXPECT_TRUE(same_bits(f.columns.V_exact_mean, f.columns.V_exact));
  for (auto w : f.columns.worst_scenario) ASSERT_EQ(w, 0);
}

// Verification on read: a V_exact that is not its worst scenario's is damage.
TEST(ScenarioColumns, CheckColumnsHoldsTheWorstScenarioToItsDesign) {
  SweepColumns c;
  c.scenarios = 2;
  c.resize(1);
  SpeedResult r;
  r.status = SpeedStatus::Feasible;
  r.feasible = true;
  r.V = 0.07;
  r.V_exact = 0.0712;
  SweepColumns per;
  per.resize(2);
  record_result(per, 0, r);
  r.V = 0.05;
  r.V_exact = 0.0531;
  record_result(per, 1, r);
  combine_scenarios(per, 0, 2, c, 0);
  EXPECT_EQ(c.worst_scenario[0], 1);
  EXPECT_EQ(c.V_exact[0], 0.0531);
  EXPECT_EQ(c.V_exact_mean[0], (0.0712 + 0.0531) / 2);
  EXPECT_EQ(check_columns(c, 10.0), std::nullopt);
  c.V_exact_scenario[1] = 0.06;
  EXPECT_NE(check_columns(c, 10.0), std::nullopt);
  c.V_exact_scenario[1] = 0.0531;
  c.worst_scenario[0] = 2;  // no such scenario
  EXPECT_NE(check_columns(c, 10.0), std::nullopt);
}

}  // namespace
}  // namespace pw
