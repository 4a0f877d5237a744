// sweep/grid: order of the grid, application of axes to designs, chunk plans, validation.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "core/model.hpp"
#include "io/job.hpp"
#include "sweep/grid.hpp"
#include "sweep/run.hpp"

namespace pw {
namespace {

SweepSpec spec(std::vector<SweepAxis> axes) {
  SweepSpec s;
  s.axes = std::move(axes);
  return s;
}

TEST(SweepGrid, CartesianProductLastAxisFastest) {
  SweepGrid g(spec({{"gait.s", {0.1, 0.2}}, {"gait.x2", {0.01, 0.02, 0.03}}, {"robot.l2", {0.15, 0.17}}}));
  ASSERT_EQ(g.size(), 12u);
  EXPECT_EQ(g.shape(), (std::vector<std::uint64_t>{2, 3, 2}));
  std::uint64_t l = 0;
  for (std::uint64_t i = 0; i < 2; ++i)
    for (std::uint64_t j = 0; j < 3; ++j)
      for (std::uint64_t k = 0; k < 2; ++k, ++l) {
        EXPECT_EQ(g.unravel(l), (std::vector<std::uint64_t>{i, j, k}));
        std::vector<std::uint64_t> idx{i, j, k};
        EXPECT_EQ(g.ravel(idx), l);
        const Design d = design_at(paper_design(), g, l);
        EXPECT_EQ(d.s, g.axes()[0].values[i]);
        EXPECT_EQ(d.x2[0], g.axes()[1].values[j]);
        EXPECT_EQ(d.l2, g.axes()[2].values[k]);
      }
}

TEST(SweepGrid, WholeArrayAndElementAxes) {
  // gait.x2 sets all four pairs; gait.x2[2] only pair (5,6).
  SweepGrid whole(spec({{"gait.x2", {-0.05, 0.1}}}));
  Design d = design_at(paper_design(), whole, 1);
  for (double x : d.x2) EXPECT_EQ(x, 0.1);

  SweepGrid elem(spec({{"gait.x2[2]", {-0.05, 0.1}}, {"gait.gamma[1]", {1, -1}}}));
  const Design base = paper_design();
  d = design_at(base, elem, 1 * 2 + 1);
  EXPECT_EQ(d.x2[0], base.x2[0]);
  EXPECT_EQ(d.x2[1], base.x2[1]);
  EXPECT_EQ(d.x2[2], 0.1);
  EXPECT_EQ(d.x2[3], base.x2[3]);
  EXPECT_EQ(d.gamma[1], -1);
  EXPECT_EQ(d.gamma[0], 1);
  // Other elements of the same array are separate parameters.
  EXPECT_NO_THROW(SweepGrid(spec({{"gait.x2[0]", {0.0}}, {"gait.x2[3]", {0.0}}})));
}

TEST(SweepGrid, DerivedValuesFollowEachPoint) {
  // a2, I2 and Delta are not set: make_model resolves them from each point's l2 and d.
  SweepGrid g(spec({{"robot.l2", {0.13, 0.25}}, {"robot.d", {0.1, 0.12}}}));
  for (std::uint64_t l = 0; l < g.size(); ++l) {
    const Design d = design_at(paper_design(), g, l);
    const Model m = make_model(d);
    EXPECT_DOUBLE_EQ(m.h, d.pipe_radius - d.d);
    EXPECT_DOUBLE_EQ(m.a2, d.l2 / 2);
    EXPECT_DOUBLE_EQ(m.I2, d.m2 * d.l2 * d.l2 / 3);
    EXPECT_DOUBLE_EQ(m.lift, 0.5 * std::min(m.h - d.l1, m.h - d.l2));
  }
}

TEST(SweepGrid, AxesFromAJobFile) {
  const Job job = parse_job(
      "[sweep]\naxes = [ { key = \"gait.s\", from = 0.1, to = 0.3, step = 0.1 },\n"
      "  { key = \"gait.x2[2]\", values = [0.14, 0.11] } ]\n",
      "grid.toml");
  SweepGrid g = check_sweep_job(job);
  ASSERT_EQ(g.shape(), (std::vector<std::uint64_t>{3, 2}));
  EXPECT_EQ(g.axes()[1].values[1], 0.11);
  const Design d = design_at(job.design, g, 5);
  EXPECT_NEAR(d.s, 0.3, 1e-15);
  EXPECT_EQ(d.x2[2], 0.11);
}

TEST(SweepGrid, RefusesBadAxes) {
  EXPECT_THROW(SweepGrid(spec({})), InputError);
  EXPECT_THROW(SweepGrid(spec({{"robot.l3", {0.1}}})), InputError);
  EXPECT_THROW(SweepGrid(spec({{"gait.s", {}}})), InputError);
  EXPECT_THROW(SweepGrid(spec({{"gait.s", {0.1}}, {"gait.s", {0.2}}})), InputError);
  EXPECT_THROW(SweepGrid(spec({{"gait.x2", {0.1}}, {"gait.x2[1]", {0.2}}})), InputError);
  EXPECT_THROW(SweepGrid(spec({{"gait.x2[1]", {0.1}}, {"gait.x2", {0.2}}})), InputError);
  EXPECT_THROW(SweepGrid(spec({{"robot.l2", {0.1, -0.1}}})), InputError);   // must be > 0
  EXPECT_THROW(SweepGrid(spec({{"gait.gamma", {1, 0.5}}})), InputError);    // +1 or -1
  EXPECT_THROW(SweepGrid(spec({{"gait.s", {0.1, 0.2, 0.1}}})), InputError); // value twice
  EXPECT_THROW(SweepGrid(spec({{"gait.s", {std::nan("")}}})), InputError);
}

TEST(SweepGrid, TrajectoriesNeedOneSampleCount) {
  Job job = parse_job("[sweep]\naxes = [ { key = \"solver.samples\", values = [50, 100] } ]\n"
                      "[output]\ntrajectories = \"all\"\n",
                      "samples.toml");
  EXPECT_THROW(check_sweep_job(job), InputError);
  job.output.trajectories = TrajectoryOutput::None;
  EXPECT_NO_THROW(check_sweep_job(job));
}

TEST(ChunkPlan, CoversTheGridOnceAndDependsOnlyOnTheJob) {
  for (std::uint64_t n : {1ull, 100ull, 255ull, 256ull, 257ull, 5000ull, 65536ull, 1000003ull, 10000000ull}) {
    const ChunkPlan p = plan_chunks(n, TrajectoryOutput::None, 100);
    EXPECT_LE(p.chunk_size, 8192u);
    EXPECT_GE(p.chunk_size, 256u);
    ASSERT_GE(p.n_chunks, 1u);
    EXPECT_EQ(p.begin(0), 0u);
    for (std::uint64_t c = 1; c < p.n_chunks; ++c) EXPECT_EQ(p.begin(c), p.end(c - 1));
    EXPECT_EQ(p.end(p.n_chunks - 1), n);
    EXPECT_LT(p.begin(p.n_chunks - 1), n);
    const ChunkPlan q = plan_chunks(n, TrajectoryOutput::None, 100);
    EXPECT_EQ(p.chunk_size, q.chunk_size);
  }
  EXPECT_EQ(plan_chunks(10'000'000, TrajectoryOutput::None, 100).chunk_size, 8192u);
  // cheap designs get larger chunks, costly ones smaller: about 2^20 samples a chunk
  EXPECT_EQ(plan_chunks(10'000'000, TrajectoryOutput::None, 20).chunk_size, 32768u);
  EXPECT_EQ(plan_chunks(10'000'000, TrajectoryOutput::None, 1).chunk_size, 65536u);
  EXPECT_EQ(plan_chunks(10'000'000, TrajectoryOutput::None, 400).chunk_size, 4096u);
  EXPECT_EQ(plan_chunks(400'000, TrajectoryOutput::None, 20).n_chunks, 13u);
  // small grids as before: ~16 chunks of at least 256
  EXPECT_EQ(plan_chunks(1271, TrajectoryOutput::None, 20).chunk_size, 256u);
  EXPECT_EQ(plan_chunks(100, TrajectoryOutput::None, 100).n_chunks, 1u);
  // "all" keeps a chunk's steps small.
  const ChunkPlan a = plan_chunks(10'000'000, TrajectoryOutput::All, 100);
  EXPECT_LE(a.chunk_size * 101 * 92 * 8, 64u << 20);
  EXPECT_GE(plan_chunks(10, TrajectoryOutput::All, 10'000'000).chunk_size, 1u);
}

TEST(SweepOptions, ShardsAndOutputs) {
  EXPECT_EQ(parse_shard("2/4"), (std::pair<int, int>{2, 4}));
  EXPECT_THROW(parse_shard("0/4"), InputError);
  EXPECT_THROW(parse_shard("5/4"), InputError);
  EXPECT_THROW(parse_shard("1-4"), InputError);
  EXPECT_THROW(parse_shard("a/b"), InputError);
  Job job;
  job.path = "configs/paper/table2.toml";
  EXPECT_EQ(default_sweep_output(job), "results/table2.h5");
  EXPECT_EQ(default_sweep_output(job, 3, 4), "results/table2.shard-3-of-4.h5");
  job.output.file = "out/x.h5";
  EXPECT_EQ(default_sweep_output(job), "out/x.h5");
  EXPECT_EQ(default_sweep_output(job, 1, 2), "out/x.shard-1-of-2.h5");
  EXPECT_EQ(chunk_directory("out/x.h5"), "out/x.h5.chunks");
  SweepOptions o;
  o.threads = -1;
  EXPECT_THROW(o.validate(), InputError);
  o.threads = 2;
  o.shard_index = 3;
  o.shard_count = 2;
  EXPECT_THROW(o.validate(), InputError);
}

}  // namespace
}  // namespace pw

namespace pw {
namespace {

// Duplicates are found by sorting a copy (O(n log n)): 300k shuffled values, one repeated.
TEST(SweepGridPrepare, DuplicateInALargeUnsortedAxis) {
  SweepSpec s;
  SweepAxis a;
  a.key = "gait.s";
  for (int i = 0; i < 300000; ++i) a.values.push_back(0.01 + 1e-7 * i);
  std::mt19937 rng(7);
  std::shuffle(a.values.begin(), a.values.end(), rng);
  s.axes.push_back(a);
  EXPECT_NO_THROW(SweepGrid{s});
  s.axes[0].values.push_back(s.axes[0].values[1234]);
  try {
    SweepGrid g(s);
    FAIL() << "duplicate not found";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("appears twice"), std::string::npos) << e.what();
  }
}

// A long axis honours the stop flag (SIGINT/SIGTERM) while it is prepared.
TEST(SweepGridPrepare, StopFlagDuringPreparation) {
  SweepSpec s;
  SweepAxis a;
  a.key = "gait.s";
  for (int i = 0; i < 2000000; ++i) a.values.push_back(0.01 + 1e-8 * i);
  s.axes.push_back(a);
  std::atomic<bool> stop{true};
  EXPECT_THROW(SweepGrid(s, &stop), PreparationStopped);
  stop = false;
  EXPECT_NO_THROW(SweepGrid(s, &stop));
  // run_sweep returns interrupted, having written nothing.
  Job job = parse_job("", "prep.toml");
  job.sweep = s;
  SweepOptions opt;
  opt.output = (std::filesystem::temp_directory_path() / ("pw_prep_" + std::to_string(::getpid()) + ".h5")).string();
  opt.quiet = true;
  stop = true;
  opt.stop = &stop;
  const SweepSummary sum = run_sweep(job, opt);
  EXPECT_TRUE(sum.interrupted);
  EXPECT_EQ(sum.computed, 0u);
  EXPECT_FALSE(std::filesystem::exists(opt.output));
  EXPECT_FALSE(std::filesystem::exists(opt.output + ".chunks"));
}

}  // namespace
}  // namespace pw

namespace pw {
namespace {

// Range axes store the decimals a user wrote: 0.13 + 8 x 0.01 is 0.21 exactly (the double of
// the literal 0.21), not 0.21000000000000002.
TEST(SweepGridPrepare, RangeValuesAreTheDecimalsWritten) {
  EXPECT_EQ(range_decimals(0.13), 2);
  EXPECT_EQ(range_decimals(0.005), 3);
  EXPECT_EQ(range_decimals(-0.15), 2);
  EXPECT_EQ(range_decimals(2.0), 0);
  const Job job = parse_job(
      "[sweep]\naxes = [ { key = \"robot.l2\", from = 0.13, to = 0.25, step = 0.01 },\n"
      "  { key = \"gait.x2\", from = -0.15, to = 0.15, step = 0.005 } ]\n",
      "dec.toml");
  const auto& l2 = job.sweep.axes[0].values;
  ASSERT_EQ(l2.size(), 13u);
  EXPECT_EQ(l2[8], 0.21);
  EXPECT_EQ(l2[12], 0.25);
  for (std::size_t k = 0; k < l2.size(); ++k) EXPECT_EQ(l2[k], std::round((0.13 + 0.01 * double(k)) * 100) / 100) << k;
  const auto& x2 = job.sweep.axes[1].values;
  ASSERT_EQ(x2.size(), 61u);
  EXPECT_EQ(x2[30], 0.0);
  EXPECT_EQ(x2[31], 0.005);
  EXPECT_EQ(x2[54], 0.12);
  char buf[32];
  for (double v : x2) {
    std::snprintf(buf, sizeof buf, "%.3f", v);
    EXPECT_EQ(std::strtod(buf, nullptr), v);
  }
}

}  // namespace
}  // namespace pw
