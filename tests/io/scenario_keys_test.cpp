// [scenarios] read by io/scenario_readers.cpp: the [sweep] table's forms (axes with zip, points),
// round trips through the resolved job, and every refusal naming the key and its line.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/job_text.hpp"
#include "io/fingerprint.hpp"
#include "io/job.hpp"
#include "job/keys.hpp"

namespace pw {
namespace {

using pw_test::parse_error;  // tests/support/job_text.hpp

// The resolved job reads back to the same job, fingerprint, text and scenarios.
void expect_scenarios_round_trip(const Job& job) {
  const std::string text = resolved_job_text(job);
  Job back;
  try {
    back = parse_job(text, "resolved.toml");
  } catch (const InputError& e) {
    ADD_FAILURE() << e.what() << "\n" << text;
    return;
  }
  EXPECT_EQ(job_fingerprint(back), job_fingerprint(job)) << text;
  EXPECT_EQ(resolved_job_text(back), text);
  EXPECT_EQ(back.scenarios.keys(), job.scenarios.keys());
  EXPECT_EQ(back.scenarios.present, job.scenarios.present);
}

TEST(ScenarioKeys, ReadInTheSweepsFormsAndParseBack) {
  const Job grid = parse_job(R"([sweep]
axes = [ { key = "gait.s", values = [0.1, 0.2] } ]
[scenarios]
axes = [ { key = "pipe.inclination", from = 0.0, to = 1.5, step = 0.5 }, { key = "pipe.roll", values = [0, 0.7] } ]
zip = [ { key = "env.mu", values = [0.5, 1.0] }, { key = "mass.m", values = [5, 6] } ]
)", "grid.toml");
  ASSERT_TRUE(grid.scenarios.present);
  EXPECT_EQ(grid.scenarios.keys(), (std::vector<std::string>{"pipe.inclination", "pipe.roll", "env.mu", "mass.m"}));
  EXPECT_EQ(grid.scenarios.set.axes[0].values, (std::vector<double>{0.0, 0.5, 1.0, 1.5}));
  EXPECT_EQ(grid.scenarios.axes_where.at(1).second, "grid.toml:4:82: scenarios.axes[1] (pipe.roll)");
  expect_scenarios_round_trip(grid);
  const Job points = parse_job(R"([scenarios]
points = [ { pipe.radius = 0.35, pipe.inclination = 0 }, { pipe.radius = 0.4, pipe.inclination = 1.5707963267948966 } ]
)", "points.toml");
  ASSERT_TRUE(points.scenarios.set.points);
  EXPECT_EQ(points.scenarios.set.points->values, (std::vector<double>{0.35, 0.0, 0.4, 1.5707963267948966}));
  expect_scenarios_round_trip(points);
  // In --set as anywhere; [scenarios] is in the resolved job only when given.
  const Job set = parse_job("", "set.toml", {"scenarios.axes=[{ key = \"pipe.radius\", values = [0.35, 0.4] }]"});
  EXPECT_TRUE(set.scenarios.present);
  expect_scenarios_round_trip(set);
  EXPECT_EQ(resolved_job_text(parse_job("", "none.toml")).find("scenarios"), std::string::npos);
}

// A points CSV next to the job is read as the sweep's is, and written inline.
TEST(ScenarioKeys, APointsCsvNextToTheJob) {
  const auto dir = std::filesystem::temp_directory_path() / ("pw_scen_csv_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "pipes.csv") << "pipe.radius,pipe.inclination\n0.35,0\n0.4,1.5707963267948966\n";
  std::ofstream(dir / "job.toml") << "[scenarios]\npoints = \"pipes.csv\"\n";
  const Job job = load_job((dir / "job.toml").string());
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(job.scenarios.set.points);
  EXPECT_EQ(job.scenarios.set.points->size(), 2u);
  expect_scenarios_round_trip(job);
}

// The scenarios are part of what a result was computed from.
TEST(ScenarioKeys, ChangeTheFingerprint) {
  const std::string sweep = "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1, 0.2] } ]\n";
  const auto a = job_fingerprint(parse_job(sweep, "a.toml"));
  const auto b = job_fingerprint(parse_job(sweep + "[scenarios]\naxes = [ { key = \"pipe.roll\", values = [0, 0.5] } ]\n", "b.toml"));
  const auto c = job_fingerprint(parse_job(sweep + "[scenarios]\naxes = [ { key = \"pipe.roll\", values = [0, 0.6] } ]\n", "c.toml"));
  EXPECT_NE(a, b);
  EXPECT_NE(b, c);
}

TEST(ScenarioKeys, RefusedNamingTheKeyAndItsLine) {
  // A key the study varies: a sweep axis, zipped key, sampled axis or points column, an optimize
  // variable, a sensitivity parameter.
  EXPECT_EQ(parse_error(R"([sweep]
axes = [ { key = "pipe.roll", values = [0, 0.5] } ]
[scenarios]
axes = [ { key = "pipe.inclination", values = [0, 1] }, { key = "pipe.roll", values = [0, 1] } ]
)"),
            "job.toml:4:65: scenarios.axes[1] (pipe.roll): 'pipe.roll' is also a [sweep] axis: a key is either varied by "
            "the study or a scenario key, not both");
  EXPECT_NE(parse_error(R"([sweep]
sampling = { method = "sobol", n = 8, seed = 1 }
axes = [ { key = "gait.s", lower = 0.1, upper = 0.3 } ]
[scenarios]
points = [ { gait.s = 0.2 } ]
)").find("job.toml:5:10: scenarios.points (gait.s): 'gait.s' is also a sampled [sweep] axis"), std::string::npos);
  EXPECT_NE(parse_error(R"([optimize]
variables = [ { key = "gait.x2", lower = -0.1, upper = 0.1 } ]
[scenarios]
axes = [ { key = "gait.x2[1]", values = [0, 0.1] } ]
)").find("job.toml:4:18: scenarios.axes[0] (gait.x2[1]): 'gait.x2[1]' is also an [optimize] variable ('gait.x2')"),
            std::string::npos);
  EXPECT_NE(parse_error(R"([sensitivity]
parameters = [ { key = "env.mu", lower = 0.5, upper = 1 } ]
[scenarios]
zip = [ { key = "env.mu", values = [0.5, 1] }, { key = "mass.m", values = [5, 6] } ]
)").find("job.toml:4:17: scenarios.zip[0] (env.mu): 'env.mu' is also a [sensitivity] parameter"), std::string::npos);
  // A solver setting is not a condition.
  EXPECT_NE(parse_error("[scenarios]\naxes = [ { key = \"solver.dv\", values = [0.001, 0.002] } ]\n")
                .find("job.toml:2:18: scenarios.axes[0] (solver.dv): 'solver.dv' is a solver setting"),
            std::string::npos);
  // A --set of a scenario key would be ignored.
  EXPECT_EQ(parse_error("[scenarios]\naxes = [ { key = \"pipe.radius\", values = [0.35, 0.4] } ]\n", {"pipe.radius=0.3"}),
            "--set pipe.radius: 'pipe.radius' is a [scenarios] key (job.toml:2:18: scenarios.axes[0] (pipe.radius)): every "
            "scenario sets its own value, so the --set would be ignored");
  // Forms that do not fit.
  EXPECT_NE(parse_error("[scenarios]\naxes = [ { key = \"pipe.radius\", lower = 0.35, upper = 0.4 } ]\n")
                .find("job.toml:2:10: scenarios.axes[0]: a scenario axis lists its values"),
            std::string::npos);
  EXPECT_NE(parse_error("[scenarios]\npoints = [ { pipe.radius = 0.35 } ]\naxes = [ { key = \"pipe.roll\", values = [0] } ]\n")
                .find("job.toml:2:10: scenarios.points: points list whole scenarios"),
            std::string::npos);
  EXPECT_NE(parse_error("[scenarios]\n").find("job.toml: [scenarios]: expected axes"), std::string::npos);
  EXPECT_NE(parse_error("[scenarios]\naxes = [ { key = \"pipe.radiu\", values = [0.35] } ]\n")
                .find("unknown parameter 'pipe.radiu'"),
            std::string::npos);
  EXPECT_NE(parse_error("[scenarios]\naxes = [ { key = \"pipe.radius\", values = [-0.35] } ]\n").find("job.toml:2:43: pipe.radius: must be > 0"),
            std::string::npos);
  EXPECT_NE(parse_error("[scenarios]\nmethod = \"grid\"\n").find("job.toml:2:1: scenarios.method: unknown key"),
            std::string::npos);
  EXPECT_NE(parse_error(R"([scenarios]
axes = [ { key = "pipe.roll", from = 0, to = 1, step = 0.001 }, { key = "pipe.inclination", from = 0, to = 1, step = 0.001 } ]
)").find("job.toml:2:73: scenarios.axes[1] (pipe.inclination): more than 10^6 scenarios"),
            std::string::npos);
}

}  // namespace
}  // namespace pw
