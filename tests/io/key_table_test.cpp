// The key table (job/job_keys.hpp) read by io/job_parse.cpp and written back by job/keys.cpp: a
// resolved job parses back to the same job, every rule says its limits and is held to them, the
// docs follow from the table, and job files are read with their limits (issue 22 items 7, 8, 14, 15).
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/job_text.hpp"
#include "tests/support/temp_dir.hpp"
#include "io/fingerprint.hpp"
#include "io/job.hpp"
#include "job/keys.hpp"

namespace pw {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

using pw_test::parse_error;  // tests/support/job_text.hpp

using pw_test::TempDir;  // tests/support/temp_dir.hpp

// A resolved job, read back, is the same job: the same fingerprint, and the same resolved text.
void expect_round_trip(const Job& job) {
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
  EXPECT_EQ(back.title, job.title);
  EXPECT_EQ(back.output.file, job.output.file);
}

TEST(KeyTable, AResolvedJobParsesBackToTheSameJob) {
  expect_round_trip(parse_job("", "defaults.toml"));
  expect_round_trip(parse_job(R"(title = "a \"quoted\" title\twith a tab"
[robot]
l2 = 0.2
a2 = 0.11
[gait]
x2 = [0.08, 0.09, 0.1, 0.11]
gamma = [1, -1, 1, -1]
lift = 0.02
[solver]
kappa = "minmax"
samples = 120
[sweep]
axes = [ { key = "gait.s", from = 0.1, to = 0.3, step = 0.05 }, { key = "gait.gamma[1]", values = [1, -1] } ]
zip = [ { key = "robot.l1", values = [0.15, 0.16] }, { key = "mass.m", values = [5, 6] } ]
[output]
file = "out dir/with space.h5"
trajectories = "best"
best = 3
precision = "float32"
)", "grid.toml"));
  expect_round_trip(parse_job(R"(
gait.lift = "max"
[sweep]
sampling = { method = "lhs", n = 64, seed = 7 }
axes = [ { key = "gait.s", lower = 0.05, upper = 0.45 }, { key = "gait.x2[1]", lower = -0.1, upper = 0.1 } ]
[sensitivity]
method = "morris"
levels = 6
bootstrap = 0
parameters = [ { key = "robot.l2", lower = 0.13, upper = 0.25 } ]
[optimize]
method = "sbplx"
variables = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.05, upper = 0.4 } ]
starts = [ [0.2, 0.1], [0.25, 0.3] ]
xtol_rel = 1e-8
)", "studies.toml"));
  expect_round_trip(parse_job(R"([sweep]
points = [ { robot.l2 = 0.2, gait.s = 0.1, gait.gamma = -1 }, { robot.l2 = 0.21, gait.s = 0.12, gait.gamma = 1 } ]
)", "inline.toml"));
  // Distributions (every kind and way of giving one) and [uncertainty], with [sweep] and
  // [sensitivity] in the same job; a [sensitivity] without parameters takes the uncertainty's.
  expect_round_trip(parse_job(R"(
[sweep]
sampling = { method = "random", n = 100, seed = 3 }
axes = [ { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.0003333333333333333, truncate = 3 },
         { key = "mass.m", distribution = "lognormal", median = 5, log_sd = 0.05 },
         { key = "mass.m1", distribution = "lognormal", mean = 1, sd = 0.05, lower = 0.9 },
         { key = "env.mu", distribution = "triangular", lower = 0.8, mode = 1.0, upper = 1.2 },
         { key = "pipe.roll", distribution = "normal", mean = 0, sd = 0.1, upper = 0.2 } ]
[sensitivity]
output = "V_exact"
[uncertainty]
method = "lhs"
n = 512
seed = 11
output = "V_exact_feasible"
quantiles = [0.01, 0.5, 0.99]
thresholds = [0.07, 0.079]
confidence = 0.9
parameters = [ { key = "robot.l2", distribution = "normal", mean = 0.15, sd = 0.001, lower = 0.148, upper = 0.152 },
               { key = "gait.s", lower = 0.25, upper = 0.35 },
               { key = "mass.m2", distribution = "lognormal", mean = 1.0, sd = 0.02, truncate = 2.5 } ]
)", "uncertain.toml"));
  expect_round_trip(parse_job(R"([sweep]
axes = [ { key = "gait.s", values = [0.1, 0.2] } ]
[scenarios]
axes = [ { key = "pipe.inclination", from = 0.0, to = 1.5, step = 0.5 } ]
zip = [ { key = "env.mu", values = [0.5, 1.0] }, { key = "mass.m", values = [5, 6] } ]
)", "scenarios.toml"));
  expect_round_trip(parse_job("[scenarios]\npoints = [ { pipe.radius = 0.35 }, { pipe.radius = 0.4 } ]\n", "scenario-points.toml"));
}

// A points CSV is written inline: the resolved job does not need the file (pickled jobs, workers).
TEST(KeyTable, AResolvedJobCarriesItsPointsCsv) {
  TempDir dir("pw_keys_");
  dir.write("d.csv", "robot.l2,gait.s\n0.2,0.1\n0.21,0.12\n");
  const Job job = load_job(dir.write("job.toml", "[sweep]\npoints = \"d.csv\"\n"));
  const std::string text = resolved_job_text(job);
  std::filesystem::remove_all(dir.path);
  const Job back = parse_job(text, "elsewhere.toml");
  EXPECT_EQ(job_fingerprint(back), job_fingerprint(job)) << text;
  ASSERT_TRUE(back.sweep.points);
  EXPECT_EQ(back.sweep.points->values, job.sweep.points->values);
}

// The fingerprint is the resolved job without the keys that do not change results.
TEST(KeyTable, TheFingerprintLeavesOutTitleAndOutputFile) {
  const Job a = parse_job("[sweep]\naxes = [ { key = \"gait.s\", values = [0.2, 0.3] } ]\n", "a.toml");
  const Job b = parse_job("title = \"B\"\n[output]\nfile = \"b.h5\"\n[sweep]\naxes = [ { key = \"gait.s\", values = [0.2, 0.3] } ]\n", "b.toml");
  EXPECT_EQ(job_fingerprint(a), job_fingerprint(b));
  EXPECT_NE(resolved_job_text(a), resolved_job_text(b));
  EXPECT_EQ(resolved_fingerprint(a).text.find("title"), std::string::npos);
}

// Issue 22 item 7: no silent clamps; a value outside a rule is refused naming the real limits, and
// the key's description says them.
TEST(KeyTable, ValuesOutsideTheirRuleAreRefusedNamingTheLimits) {
  const std::string sens = "[sensitivity]\nparameters = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n";
  EXPECT_HAS(parse_error(sens + "levels = 1001\n"), "sensitivity.levels: expected an even integer in [2, 1000], got 1001");
  EXPECT_HAS(parse_error(sens + "levels = 5\n"), "expected an even integer in [2, 1000], got 5");
  EXPECT_HAS(parse_error(sens + "bootstrap = 1000000000\n"),
             "sensitivity.bootstrap: expected 0 or an integer in [2, 10^6], got 1000000000");
  EXPECT_HAS(parse_error(sens + "bootstrap = 1\n"), "expected 0 or an integer in [2, 10^6], got 1");
  EXPECT_HAS(parse_error(sens + "n = 100000000\n"), "sensitivity.n: expected an integer in [2, 10^7], got 100000000");
  EXPECT_HAS(parse_error(sens + "confidence = 1\n"), "sensitivity.confidence: expected a number in (0, 1), got 1");
  EXPECT_HAS(parse_error("[output]\nbest = 0\n"), "output.best: expected an integer in [1, 2^30], got 0");
  EXPECT_HAS(parse_error("[sweep]\nsampling = { method = \"sobol\", n = 100000001 }\naxes = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n"),
             "sweep.sampling.n: expected an integer in [2, 10^8], got 100000001");
  EXPECT_HAS(parse_error("", {"solver.samples=100000000"}), "solver.samples");
  EXPECT_HAS(parse_error("", {"solver.samples=100000000"}), "10^7");
  EXPECT_EQ(parse_error(sens + "levels = 1000\nbootstrap = 1000000\n"), "");
  for (const auto& k : job_keys()) {
    if (k.key == "sensitivity.levels") {
      EXPECT_HAS(k.description, "an even integer in [2, 1000]");
    }
    if (k.key == "sensitivity.bootstrap") {
      EXPECT_HAS(k.description, "0 or an integer in [2, 10^6]");
    }
    if (k.key == "solver.samples") {
      EXPECT_HAS(k.description, "10^7");
    }
    if (k.key == "output.trajectories") {
      EXPECT_HAS(k.description, "one of \"none\", \"best\", \"all\"");
    }
  }
}

// Issue 22 item 8: a job file has a size limit; a device that never ends is refused at once.
TEST(KeyTable, AJobFileThatNeverEndsIsRefused) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_FAIL() << "no /dev/zero on this machine";
  std::string e;
  try {
    load_job("/dev/zero");
  } catch (const InputError& x) {
    e = x.what();
  }
  EXPECT_HAS(e, "job file '/dev/zero' is larger than 64 MiB");
}

// Issue 22 item 14: a UTF-8 byte order mark before the first key is not part of it.
TEST(KeyTable, AByteOrderMarkIsDropped) {
  TempDir dir("pw_keys_");
  const Job job = load_job(dir.write("bom.toml", "\xEF\xBB\xBFgait.s = 0.2\n[robot]\nl2 = 0.21\n"));
  EXPECT_EQ(job.design.s, 0.2);
  EXPECT_EQ(job.design.l2, 0.21);
}

// Issue 22 item 15: a long explicit axis is read in O(n log n); its first repeated value is named
// with the earlier one, as before.
TEST(KeyTable, LongExplicitAxesAndTheirFirstRepeat) {
  const int n = 200000;
  std::ostringstream values;
  for (int i = 0; i < n; ++i) values << (i ? ", " : "") << 0.1 + i * 1e-6;
  const std::string axis = "[sweep]\naxes = [ { key = \"gait.s\", values = [" + values.str();
  const Job job = parse_job(axis + "] } ]\n", "long.toml");
  ASSERT_EQ(job.sweep.axes[0].values.size(), std::size_t(n));
  // Two repeats: the first in file order is reported, with the earlier value it repeats.
  const std::string e = parse_error(axis + ", 0.100007, 0.1] } ]\n");
  EXPECT_HAS(e, "values[" + std::to_string(n) + "]");
  EXPECT_HAS(e, "value 0.100007 appears twice (also values[7])");
}

// The docs follow from the table: docs/KEYS.md is `pipewalker keys --markdown`.
TEST(KeyTable, DocsKeysIsTheTable) {
  std::ifstream f(std::string(PIPEWALKER_SOURCE_DIR) + "/docs/KEYS.md");
  std::stringstream ss;
  ss << f.rdbuf();
  EXPECT_EQ(ss.str(), job_keys_markdown(job_keys()))
      << "docs/KEYS.md differs from the key table: regenerate it with build/bin/pipewalker keys --markdown > docs/KEYS.md";
}

}  // namespace
}  // namespace pw
