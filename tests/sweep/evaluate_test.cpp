// A list of designs evaluated like a sweep (sweep/evaluate.hpp): the sweep's bits for the same
// designs, for any thread count; bad lists refused naming the key.
#include "sweep/evaluate.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "core/model.hpp"
#include "io/job.hpp"
#include "sweep/grid.hpp"

#include "tests/support/same_bits.hpp"

namespace pw {
namespace {

using pw_test::same_bits;

const char* kJob = R"(
[sweep]
axes = [ { key = "robot.l2", values = [0.13, 0.19, 0.25] },
         { key = "gait.s", from = 0.02, to = 0.46, step = 0.04 },
         { key = "gait.x2[1]", values = [0.15, 0.05, -0.05, -0.15] } ]
)";

TEST(EvaluateDesignList, EqualsTheSweepsEvaluationForAnyThreadCount) {
  const Job job = parse_job(kJob, "list.toml");
  const SweepGrid grid(job.sweep);
  // The sweep's way: design_at + sweep_evaluate + record_result, one design at a time.
  SweepColumns ref;
  ref.resize(grid.size());
  SpeedWorkspace ws;
  std::vector<std::string> keys;
  std::vector<std::vector<double>> columns(grid.rank());
  for (const auto& a : grid.axes()) keys.push_back(a.key);
  for (std::uint64_t i = 0; i < grid.size(); ++i) {
    record_result(ref, i, sweep_evaluate(make_model(design_at(job.design, grid, i)), ws));
    const auto idx = grid.unravel(i);
    for (std::size_t k = 0; k < grid.rank(); ++k) columns[k].push_back(grid.axes()[k].values[idx[k]]);
  }
  int feasible = 0;
  for (auto f : ref.feasible) feasible += f;
  EXPECT_GT(feasible, 10);
  EXPECT_LT(feasible, int(grid.size()));
  const PointSet points = points_from_columns(keys, columns);
  for (int threads : {1, 2, 5}) {
    SweepColumns c;
    ASSERT_TRUE(evaluate_design_list(job, points, threads, c));
    EXPECT_TRUE(same_bits(c.V, ref.V)) << threads;
    EXPECT_TRUE(same_bits(c.V_exact, ref.V_exact)) << threads;
    EXPECT_TRUE(same_bits(c.binding_phase, ref.binding_phase)) << threads;
    EXPECT_TRUE(same_bits(c.status, ref.status)) << threads;
    EXPECT_TRUE(same_bits(c.feasible, ref.feasible)) << threads;
    EXPECT_TRUE(same_bits(c.binding_leg, ref.binding_leg)) << threads;
    EXPECT_TRUE(same_bits(c.binding_joint, ref.binding_joint)) << threads;
    EXPECT_TRUE(same_bits(c.binding_condition, ref.binding_condition)) << threads;
  }
}

TEST(EvaluateDesignList, RefusesBadLists) {
  auto message = [](const std::pair<std::vector<std::string>, std::vector<std::vector<double>>>& l) {
    try {
      points_from_columns(l.first, l.second);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message({{"robot.nope"}, {{0.1}}}), "robot.nope: unknown parameter (expected a numeric job key, see `pipewalker keys`)");
  EXPECT_EQ(message({{"gait.s"}, {{0.2, -0.2}}}), "gait.s[design 1] = -0.2: must be > 0");
  EXPECT_EQ(message({{"gait.s", "gait.x2"}, {{0.2, 0.3}, {0.1}}}), "gait.x2: expected 2 values (as many as gait.s), got 1");
  EXPECT_EQ(message({{"gait.x2", "gait.x2[2]"}, {{0.1}, {0.1}}}), "gait.x2[2]: overlaps 'gait.x2' (each parameter at most once)");
  EXPECT_EQ(message({{"gait.gamma[0]"}, {{0.5}}}), "gait.gamma[0][design 0] = 0.5: must be +1 or -1");
  EXPECT_EQ(message({{"gait.s"}, {{0.2}}}), "");
}

}  // namespace
}  // namespace pw
