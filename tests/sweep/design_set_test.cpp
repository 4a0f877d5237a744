// sweep/design_set: make_design_set for each kind of study: a grid (with [define]), a zip, a point
// list, a sampled set, a sensitivity and an uncertainty study. Counts, the designs at given
// indices against the job's axes (C order, last axis fastest), coordinates, variables, v_max and
// attributes; no study or a derived value a key does not allow refused.
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/parameters.hpp"
#include "io/job.hpp"
#include "sweep/design_set.hpp"

namespace pw {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

using Attributes = std::vector<std::pair<std::string, std::string>>;

double get(const Design& d, const char* key) { return find_parameter(key)->get(d); }

std::string error_of(const Job& job) {
  try {
    make_design_set(job);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(DesignSet, GridWithDefineInCOrder) {
  const Job job = parse_job(R"([define]
motor = 1.0
"drives.hip.current_torque" = "43 * define.motor"
[sweep]
axes = [ { key = "define.motor", values = [0.5, 1.0] }, { key = "robot.l1", values = [0.13, 0.14, 0.15] } ]
)", "grid.toml");
  const auto set = make_design_set(job);
  ASSERT_EQ(set->count(), 6u);
  const Design d4 = set->design_at(4);  // (motor 1, l1 2nd): 4 = 1 * 3 + 1
  EXPECT_EQ(d4.l1, 0.14);
  EXPECT_DOUBLE_EQ(get(d4, "drives.hip.current_torque"), 43.0);
  const Design d2 = set->design_at(2);  // (motor 0.5, l1 3rd)
  EXPECT_EQ(d2.l1, 0.15);
  EXPECT_DOUBLE_EQ(get(d2, "drives.hip.current_torque"), 21.5);
  const auto c = set->coordinates();
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].key, "define.motor");
  EXPECT_EQ(c[1].values, (std::vector<double>{0.13, 0.14, 0.15}));
  EXPECT_TRUE(set->variables().empty());
  EXPECT_TRUE(set->attributes().empty());
  EXPECT_EQ(set->v_max(), job.design.solver.v_max);
  EXPECT_TRUE(set->varies("robot.l1"));
  EXPECT_FALSE(set->varies("robot.l2"));
  // A value [define] derives that the key does not allow: l2 = 0.5 - 0.7 < 0 at design 0.
  const Job bad = parse_job("[define]\nmotor = 1.0\n\"robot.l2\" = \"define.motor - 0.7\"\n[sweep]\n"
                            "axes = [ { key = \"define.motor\", values = [0.5, 1.0] } ]\n", "bad.toml");
  const std::string e = error_of(bad);
  EXPECT_HAS(e, "design 0");
  EXPECT_HAS(e, "robot.l2");
}

TEST(DesignSet, ZipIsTheLastDimension) {
  const Job job = parse_job(R"([sweep]
axes = [ { key = "gait.s", values = [0.1, 0.2] }, { key = "solver.v_max", values = [4.0, 30.0] } ]
zip = [ { key = "robot.l1", values = [0.17, 0.18] }, { key = "robot.l2", values = [0.15, 0.16] } ]
)", "zip.toml");
  const auto set = make_design_set(job);
  ASSERT_EQ(set->count(), 8u);
  const Design d = set->design_at(5);  // 5 = (s 2nd, v_max 1st, zip 2nd): 1 * 4 + 0 * 2 + 1
  EXPECT_EQ(d.s, 0.2);
  EXPECT_EQ(d.solver.v_max, 4.0);
  EXPECT_EQ(d.l1, 0.18);
  EXPECT_EQ(d.l2, 0.16);
  EXPECT_EQ(set->design_at(2).l1, 0.17);
  EXPECT_EQ(set->design_at(2).solver.v_max, 30.0);
  const auto c = set->coordinates();
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[2].key, "zip");
  const auto v = set->variables();
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1].key, "robot.l2");
  EXPECT_EQ(v[1].over, "zip");
  EXPECT_EQ(v[1].values, (std::vector<double>{0.15, 0.16}));
  EXPECT_EQ(set->v_max(), std::max(30.0, job.design.solver.v_max));
}

TEST(DesignSet, PointList) {
  const Job job = parse_job(R"([sweep]
points = [ { robot.l2 = 0.2, solver.v_max = 3 }, { robot.l2 = 0.21, solver.v_max = 27 }, { robot.l2 = 0.22, solver.v_max = 5 } ]
)", "points.toml");
  const auto set = make_design_set(job);
  ASSERT_EQ(set->count(), 3u);
  EXPECT_EQ(set->design_at(1).l2, 0.21);
  EXPECT_EQ(set->design_at(2).solver.v_max, 5.0);
  EXPECT_EQ(set->coordinates()[0].key, "design");
  EXPECT_EQ(set->coordinates()[0].values, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(set->variables()[0].values, (std::vector<double>{0.2, 0.21, 0.22}));
  EXPECT_EQ(set->v_max(), 27.0);
  EXPECT_EQ(set->attributes(), (Attributes{{"design_set", "points"}, {"points_source", "inline"}}));
}

TEST(DesignSet, SampledSetFillsTheStrata) {
  const Job job = parse_job(R"([sweep]
sampling = { method = "lhs", n = 64, seed = 7 }
axes = [ { key = "gait.s", lower = 0.05, upper = 0.45 } ]
)", "sampled.toml");
  const auto set = make_design_set(job);
  ASSERT_EQ(set->count(), 64u);
  std::set<int> strata;
  for (std::uint64_t i = 0; i < 64; ++i) strata.insert(int(std::floor((set->design_at(i).s - 0.05) / 0.4 * 64)));
  EXPECT_EQ(strata.size(), 64u);  // LHS: one design in each of the 64 strata of [0.05, 0.45)
  EXPECT_EQ(*strata.begin(), 0);
  EXPECT_EQ(*strata.rbegin(), 63);
  EXPECT_EQ(set->attributes(), (Attributes{{"design_set", "sampling"}, {"sampling_method", "lhs"},
                                           {"sampling_seed", "7"}, {"sampling_scramble", "shift"}}));
}

TEST(DesignSet, SensitivityAndUncertaintyStudies) {
  Job job = parse_job(R"([sweep]
axes = [ { key = "gait.s", values = [0.1, 0.2] } ]
[sensitivity]
n = 8
parameters = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.05, upper = 0.4 } ]
[uncertainty]
method = "random"
n = 16
seed = 9
parameters = [ { key = "mass.m", distribution = "lognormal", median = 5, log_sd = 0.05 } ]
)", "studies.toml");
  EXPECT_EQ(make_design_set(job)->count(), 2u);  // the job's study is the sweep
  job.study = Study::Sensitivity;
  const auto s = make_design_set(job);
  ASSERT_EQ(s->count(), 8u * (2 + 2));  // Saltelli: n (d + 2)
  EXPECT_EQ(s->attributes(), (Attributes{{"design_set", "sensitivity"}, {"sensitivity_method", "sobol"}}));
  for (std::uint64_t j = 0; j < 8; ++j) {  // block A, A_B^1, A_B^2, B: A_B^1 takes l2 from B, s from A
    const Design a = s->design_at(4 * j), ab1 = s->design_at(4 * j + 1), b = s->design_at(4 * j + 3);
    EXPECT_EQ(ab1.l2, b.l2);
    EXPECT_EQ(ab1.s, a.s);
    EXPECT_TRUE(a.l2 >= 0.13 && a.l2 <= 0.25 && b.s >= 0.05 && b.s <= 0.4);
  }
  EXPECT_FALSE(s->varies("gait.x2"));
  job.study = Study::Uncertainty;
  const auto u = make_design_set(job);
  ASSERT_EQ(u->count(), 16u);
  EXPECT_EQ(u->attributes(), (Attributes{{"design_set", "uncertainty"}, {"sampling_method", "random"},
                                         {"sampling_seed", "9"}, {"sampling_scramble", "shift"}}));
  const auto m = u->variables().at(0);
  EXPECT_EQ(m.key, "mass.m");
  for (std::uint64_t i = 0; i < 16; ++i) {
    EXPECT_EQ(u->design_at(i).m, m.values[i]);
    EXPECT_NEAR(std::log(m.values[i] / 5), 0, 5 * 0.05);  // within 5 sd of the log
  }
  EXPECT_EQ(u->design_at(0).s, job.design.s);  // the sweep's axis is not the study's
}

TEST(DesignSet, RefusesNoStudy) {
  Job job = parse_job("[robot]\nl2 = 0.2\n", "none.toml");
  EXPECT_HAS(error_of(job), "none.toml: no [sweep] axes: nothing to sweep");
  job.study = Study::Sensitivity;
  EXPECT_EQ(error_of(job), "none.toml: no [sensitivity] table");
  job.study = Study::Uncertainty;
  EXPECT_EQ(error_of(job), "none.toml: no [uncertainty] table");
  const Job only = parse_job("[sensitivity]\nparameters = [ { key = \"robot.l2\", lower = 0.13, upper = 0.25 } ]\n", "s.toml");
  EXPECT_HAS(error_of(only), "its [sensitivity] study runs with pipewalker sensitivity");
}

}  // namespace
}  // namespace pw
