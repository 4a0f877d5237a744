// [scenarios] end to end: `speed` prints every scenario (text and --json), each equal to a plain
// `speed` with the scenario's values set by hand; a sweep over scenarios resumes, shards and merges
// to the same file; report says so; optimize and sensitivity take each design's worst scenario;
// the stored steps are the worst scenario's; bad scenarios exit 2 with nothing written.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/sweep_file.hpp"
#include "tests/support/cli_support.hpp"
#include "tests/support/h5_dump.hpp"

namespace {

namespace fs = std::filesystem;
using pw_test::g17;
using pw_test::run_pipewalker;
using pw_test::shell_quote;

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

class ScenariosCli : public pw_test::ScratchTest {
 protected:
  ScenariosCli() : ScratchTest("pw_scenarios_cli_") {}
  pw_test::CliResult pw(const std::string& args) { return run_pipewalker(dir_, args, dir_); }
};

// Table 1's orientations of the pipe, a subset: level, vertical, rolled.
const char* kScenarios = R"([scenarios]
axes = [ { key = "pipe.roll", values = [0.0, 0.7853981633974483] },
         { key = "pipe.inclination", values = [0.0, 0.7853981633974483, 1.5707963267948966] } ]
)";

// ~1000 designs: four chunks, so resume and shards have something to split.
const char* kGrid = R"([sweep]
axes = [ { key = "robot.l2", values = [0.15, 0.2, 0.25] },
         { key = "gait.s", from = 0.02, to = 0.6, step = 0.02 },
         { key = "gait.x2", from = -0.3, to = 0.3, step = 0.05 } ]
)";

TEST_F(ScenariosCli, SpeedGivesEveryScenarioEachAsAPlainSpeedOfItsValues) {
  write("job.toml", std::string("[gait]\ns = 0.25\nx2 = 0.11\n") + kScenarios);
  write("plain.toml", "[gait]\ns = 0.25\nx2 = 0.11\n");
  const auto r = pw("speed job.toml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenarios"].size(), 6u);
  double min_exact = INFINITY, sum = 0;
  std::size_t argmin = 0;
  for (std::size_t s = 0; s < 6; ++s) {
    const auto& e = j["scenarios"][s];
    EXPECT_EQ(e["scenario"], s);
    // The scenario's values set by hand on a job without [scenarios]: the same V and V_exact.
    const auto p = pw("speed plain.toml --json --set pipe.roll=" + g17(e["point"]["pipe.roll"].get<double>()) +
                      " --set pipe.inclination=" + g17(e["point"]["pipe.inclination"].get<double>()));
    ASSERT_EQ(p.code, 0) << p.err;
    const auto q = nlohmann::json::parse(p.out);
    EXPECT_EQ(e["V"], q["V"]) << s;
    EXPECT_EQ(e["V_exact"], q["V_exact"]) << s;
    EXPECT_EQ(e["status"], q["status"]) << s;
    EXPECT_EQ(e["binding"], q["binding"]) << s;
    const double v = e["V_exact"].get<double>();
    if (v < min_exact) min_exact = v, argmin = s;
    sum += v;
  }
  EXPECT_EQ(j["V_exact"].get<double>(), min_exact);
  EXPECT_EQ(j["worst_scenario"], argmin);
  EXPECT_EQ(j["V_exact_mean"].get<double>(), sum / 6);
  EXPECT_EQ(j["units"]["pipe.roll"], "rad");
  EXPECT_TRUE(j["margins"].is_object());  // the worst scenario's
  const auto text = pw("speed job.toml");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_HAS(text.out, "6 scenarios (* the worst");
  EXPECT_HAS(text.out, std::to_string(argmin) + " *");
  EXPECT_HAS(text.out, "V_exact_mean");
}

TEST_F(ScenariosCli, AnInfeasibleScenarioMakesTheDesignInfeasibleNamingIt) {
  // A second link too long for the smaller pipe's clearance: infeasible there only.
  write("job.toml", "[robot]\nl2 = 0.25\n[scenarios]\npoints = [ { pipe.radius = 0.4 }, { pipe.radius = 0.3 } ]\n");
  const auto r = pw("speed job.toml --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["feasible"], false);
  EXPECT_EQ(j["worst_scenario"], 1);
  EXPECT_TRUE(j["V_exact_mean"].is_null());
  EXPECT_EQ(j["scenarios"][0]["feasible"], true);
  EXPECT_FALSE(j["condition"].is_null());
  const auto text = pw("speed job.toml");
  EXPECT_HAS(text.out, "worst      scenario 1 (pipe.radius = 0.3)");
}

TEST_F(ScenariosCli, SweepResumesShardsAndMergesToTheSameFile) {
  write("job.toml", std::string(kGrid) + kScenarios);
  const auto whole = pw("sweep job.toml -o whole.h5 -j 2");
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_HAS(whole.err, "designs x 6 scenarios in");
  const pw::SweepFileContents f = pw::read_sweep_file(path("whole.h5"));
  ASSERT_EQ(f.columns.scenarios, 6u);
  ASSERT_EQ(f.scenarios.size(), 2u);
  // -j 1 equal bit for bit
  ASSERT_EQ(pw("sweep job.toml -o j1.h5 -j 1 --quiet").code, 0);
  pw_test::expect_same_datasets(path("whole.h5"), path("j1.h5"));
  // Stopped after its first chunk, then resumed: the same datasets.
  const auto first = pw_test::read_command("cd " + shell_quote(dir_.string()) + " && PIPEWALKER_TEST_HOOK=stop-after-chunk=1 " +
                                           shell_quote(pw_test::kExe) + " sweep job.toml -o resumed.h5 -j 2 --quiet 2>&1");
  EXPECT_NE(first.code, 0) << first.out;
  ASSERT_TRUE(fs::exists(path("resumed.h5.chunks"))) << first.out;
  ASSERT_EQ(pw("sweep job.toml -o resumed.h5 -j 2 --quiet --resume").code, 0);
  pw_test::expect_same_datasets(path("whole.h5"), path("resumed.h5"));
  // Two shards merged.
  ASSERT_EQ(pw("sweep job.toml -o p1.h5 --shard 1/2 --quiet").code, 0);
  ASSERT_EQ(pw("sweep job.toml -o p2.h5 --shard 2/2 --quiet").code, 0);
  const auto merged = pw("merge merged.h5 p1.h5 p2.h5 --quiet");
  ASSERT_EQ(merged.code, 0) << merged.err;
  pw_test::expect_same_datasets(path("whole.h5"), path("merged.h5"));
  // report: the worst over the scenarios, the mean and the worst one in --csv.
  const auto rep = pw("report whole.h5");
  ASSERT_EQ(rep.code, 0) << rep.err;
  EXPECT_HAS(rep.out, "V: each design's worst over 6 scenarios of pipe.roll, pipe.inclination");
  const auto csv = pw("report whole.h5 --csv");
  EXPECT_HAS(csv.out.substr(0, csv.out.find('\n')), "V_exact_mean,worst_scenario,worst pipe.roll,worst pipe.inclination");
}

TEST_F(ScenariosCli, StoredStepsAreTheWorstScenarios) {
  write("job.toml", std::string(kGrid) + kScenarios + "[output]\ntrajectories = \"best\"\nbest = 3\n");
  ASSERT_EQ(pw("sweep job.toml -o best.h5 --quiet").code, 0);
  // Each stored step's design_values hold its worst scenario's inclination and roll, and the
  // step's speed is the design's V.
  const auto out = pw_test::read_command(
      "cd " + shell_quote(dir_.string()) +
      " && /usr/bin/python3 -c \"import h5py, numpy as np\n"
      "f = h5py.File('best.h5')\n"
      "t = f['trajectories']\n"
      "keys = [k.decode() if isinstance(k, bytes) else k for k in t['parameter'][:]]\n"
      "V = f['V'][:].ravel(); w = f['worst_scenario'][:].ravel()\n"
      "inc, roll = f['pipe.inclination'][:], f['pipe.roll'][:]\n"
      "for d, speed, row in zip(t['design'][:], t['speed'][:], t['design_values'][:]):\n"
      "    assert speed == V[d], (speed, V[d])\n"
      "    assert row[keys.index('pipe.inclination')] == inc[w[d]] and row[keys.index('pipe.roll')] == roll[w[d]], d\n"
      "print(len(t['design'][:]), len(set(w)))\"");
  EXPECT_EQ(out.code, 0) << out.out;
  EXPECT_EQ(out.out.substr(0, 2), "3 ") << out.out;
}

TEST_F(ScenariosCli, OptimizeMaximisesTheWorstScenario) {
  write("job.toml", std::string(kScenarios) + R"([optimize]
variables = [ { key = "gait.s", lower = 0.05, upper = 0.45 }, { key = "gait.x2", lower = -0.2, upper = 0.2 } ]
starts = [ [0.25, 0.11] ]
)");
  const auto r = pw("optimize job.toml -o opt.h5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["scenarios"].size(), 6u);
  // The returned design re-evaluated by speed (with the job's scenarios) gives the reported values.
  const auto s = pw("speed job.toml --json --set gait.s=" + g17(j["point"]["gait.s"].get<double>()) +
                    " --set gait.x2=" + g17(j["point"]["gait.x2"].get<double>()));
  ASSERT_EQ(s.code, 0) << s.err;
  const auto q = nlohmann::json::parse(s.out);
  EXPECT_EQ(j["V_exact"], q["V_exact"]);
  EXPECT_EQ(j["worst_scenario"], q["worst_scenario"]);
  EXPECT_EQ(j["V_exact_mean"], q["V_exact_mean"]);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(j["scenarios"][k]["V_exact"], q["scenarios"][k]["V_exact"]) << k;
  // Better in its worst scenario than the start.
  EXPECT_GT(j["V_exact"].get<double>(), j["starts"][0]["start_V_exact"].get<double>());
}

TEST_F(ScenariosCli, SensitivityAnalysesEachDesignsWorstScenario) {
  write("job.toml", std::string(kScenarios) + R"([sensitivity]
n = 16
seed = 5
bootstrap = 0
parameters = [ { key = "gait.s", lower = 0.05, upper = 0.45 }, { key = "gait.x2", lower = -0.2, upper = 0.2 } ]
)");
  const auto r = pw("sensitivity job.toml -o sens.h5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const pw::SweepFileContents f = pw::read_sweep_file(path("sens.h5"));
  EXPECT_EQ(f.columns.scenarios, 6u);
  EXPECT_EQ(f.columns.size(), 16u * 4u);
}

TEST_F(ScenariosCli, BadScenariosExit2WritingNothing) {
  write("axis.toml", std::string(kGrid) + "[scenarios]\naxes = [ { key = \"gait.s\", values = [0.1, 0.2] } ]\n");
  auto r = pw("sweep axis.toml -o out.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.err, "axis.toml:6:18: scenarios.axes[0] (gait.s): 'gait.s' is also a [sweep] axis");
  EXPECT_FALSE(fs::exists(path("out.h5")));
  write("set.toml", kScenarios);
  r = pw("speed set.toml --set pipe.roll=0.1");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.err, "--set pipe.roll: 'pipe.roll' is a [scenarios] key (set.toml:2:18: scenarios.axes[0] (pipe.roll))");
  r = pw("speed set.toml --set 'scenarios.axes=[{ key = \"solver.samples\", values = [100, 200] }]'");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.err, "'solver.samples' is a solver setting");
}

}  // namespace
