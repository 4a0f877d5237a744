// io/study_key_readers: sampled parameters with their distributions ([sweep] sampled axes,
// [sensitivity] and [uncertainty] parameters) and the [uncertainty] table read from job files;
// every bad distribution parameter names the file, line and key and what was expected.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "tests/support/job_text.hpp"
#include "io/job.hpp"

namespace pw {
namespace {

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

using pw_test::parse_error;  // tests/support/job_text.hpp

std::string uncertain(const std::string& parameter) {
  return "[uncertainty]\nn = 16\nparameters = [\n  " + parameter + "\n]\n";
}

TEST(StudyKeyReaders, EveryDistributionAndItsEnds) {
  const Job job = parse_job(R"([uncertainty]
method = "lhs"
n = 2048
seed = 5
output = "V"
quantiles = [0.1, 0.9]
thresholds = [0.07, 0.08]
confidence = 0.9
parameters = [
  { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.001, truncate = 3 },
  { key = "pipe.roll", distribution = "normal", mean = 0.0, sd = 0.1 },
  { key = "robot.l2", distribution = "normal", mean = 0.15, sd = 0.001, lower = 0.149 },
  { key = "mass.m", distribution = "lognormal", median = 5, log_sd = 0.05 },
  { key = "mass.m1", distribution = "lognormal", mean = 1, sd = 0.05, truncate = 2 },
  { key = "env.mu", distribution = "triangular", lower = 0.8, mode = 0.8, upper = 1.2 },
  { key = "gait.s", lower = 0.25, upper = 0.35 },
]
)", "job.toml");
  const UncertaintySpec& u = job.uncertainty;
  EXPECT_TRUE(u.present);
  EXPECT_EQ(u.method, SamplingMethod::Lhs);
  EXPECT_EQ(u.n, 2048u);
  EXPECT_EQ(u.output, "V");
  EXPECT_EQ(u.quantiles, (std::vector<double>{0.1, 0.9}));
  EXPECT_EQ(u.thresholds, (std::vector<double>{0.07, 0.08}));
  EXPECT_EQ(u.confidence, 0.9);
  ASSERT_EQ(u.parameters.size(), 7u);
  const auto& p = u.parameters;
  EXPECT_EQ(p[0].distribution.kind, DistributionKind::Normal);
  EXPECT_DOUBLE_EQ(p[0].lower, 0.147);
  EXPECT_DOUBLE_EQ(p[0].upper, 0.153);
  EXPECT_FALSE(p[0].distribution.cut_lower);
  EXPECT_TRUE(std::isinf(p[1].lower) && p[1].lower < 0);  // pipe.roll takes any number: uncut
  EXPECT_TRUE(std::isinf(p[1].upper));
  EXPECT_EQ(p[2].lower, 0.149);
  EXPECT_TRUE(p[2].distribution.cut_lower);
  EXPECT_TRUE(std::isinf(p[2].upper));  // robot.l2 > 0: an upper side may stay uncut
  EXPECT_EQ(p[3].distribution.kind, DistributionKind::Lognormal);
  EXPECT_EQ(p[3].lower, 0.0);
  EXPECT_NEAR(p[4].lower, std::exp(p[4].distribution.log_mu() - 2 * p[4].distribution.log_sigma()), 1e-15);
  EXPECT_EQ(p[5].distribution.kind, DistributionKind::Triangular);
  EXPECT_EQ(p[5].distribution.mode, 0.8);
  EXPECT_EQ(p[6].distribution.kind, DistributionKind::Uniform);
  // Defaults, and a [sensitivity] without parameters: the uncertainty's, the same inputs.
  const Job d = parse_job("[sensitivity]\nn = 64\n" + uncertain("{ key = \"env.mu\", lower = 0.8, upper = 1.2 }"), "job.toml");
  EXPECT_EQ(d.uncertainty.method, SamplingMethod::Sobol);
  EXPECT_EQ(d.uncertainty.output, "V_exact");
  EXPECT_EQ(d.uncertainty.quantiles, (std::vector<double>{0.05, 0.5, 0.95}));
  EXPECT_TRUE(d.uncertainty.thresholds.empty());
  ASSERT_EQ(d.sensitivity.parameters.size(), 1u);
  EXPECT_EQ(d.sensitivity.parameters[0].key, "env.mu");
}

TEST(StudyKeyReaders, SampledSweepAxesTakeDistributions) {
  const Job job = parse_job(R"([sweep]
sampling = { method = "random", n = 10 }
axes = [ { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.001, truncate = 2 } ]
)", "job.toml");
  ASSERT_EQ(job.sweep.bounded.size(), 1u);
  EXPECT_DOUBLE_EQ(job.sweep.bounded[0].upper, 0.152);
}

// Bad distribution parameters: the file, the line of the field at fault (or of the parameter),
// the key and what was expected.
TEST(StudyKeyReaders, BadParametersNameTheLineAndKey) {
  struct Case {
    std::string parameter, expect_line, expect;
  };
  const std::vector<Case> cases = {
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0, truncate = 3 }", "job.toml:4:",
       "uncertainty.parameters[0] (robot.l1).sd: expected sd > 0, got 0"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = -0.001, truncate = 3 }", "job.toml:4:",
       "expected sd > 0, got -0.001"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.005, sd = 0.001 }", "job.toml:4:",
       "reaches -0.0033 (uncut: sampled to 8.3 sd below the mean), but 'robot.l1' must be > 0"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.001, sd = 0.001, truncate = 3 }", "job.toml:4:",
       "reaches -0.002"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0.001, truncate = 3, lower = 0.1 }",
       "job.toml:4:", "give truncate or lower/upper, not both"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0.001, lower = 0.16, upper = 0.14 }",
       "job.toml:4:", "expected lower < upper, got lower = 0.16, upper = 0.14"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0.001, lower = 0.2, upper = 0.3 }",
       "job.toml:4:", "lies more than 8.3 sd from the mean"},
      {"{ key = \"robot.l1\", distribution = \"normal\", sd = 0.001, truncate = 3 }", "job.toml:4:",
       "missing field 'mean' (a normal distribution takes mean and sd"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0.001, truncate = 0 }", "job.toml:4:",
       "expected truncate > 0, got 0"},
      {"{ key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0.001, mode = 0.15, truncate = 3 }",
       "job.toml:4:", "(robot.l1).mode: not a field of a normal distribution"},
      {"{ key = \"mass.m\", distribution = \"lognormal\", median = 0, log_sd = 0.1 }", "job.toml:4:",
       "(mass.m).median: expected median > 0, got 0"},
      {"{ key = \"mass.m\", distribution = \"lognormal\", median = 5, log_sd = 0.1, sd = 0.2 }", "job.toml:4:",
       "give median and log_sd, or mean and sd, not both"},
      {"{ key = \"mass.m\", distribution = \"lognormal\", mean = -1, sd = 0.1 }", "job.toml:4:", "expected mean > 0"},
      {"{ key = \"gait.tau_ratio\", distribution = \"lognormal\", median = 0.02, log_sd = 1 }", "job.toml:4:",
       "but 'gait.tau_ratio' must be in [0, 0.25)"},
      {"{ key = \"env.mu\", distribution = \"triangular\", lower = 0.8, mode = 1.3, upper = 1.2 }", "job.toml:4:",
       "(env.mu).mode: expected lower <= mode <= upper, got mode = 1.3 outside [0.8, 1.2]"},
      {"{ key = \"env.mu\", distribution = \"triangular\", lower = 1.2, mode = 1.0, upper = 0.8 }", "job.toml:4:",
       "expected lower < upper"},
      {"{ key = \"env.mu\", distribution = \"triangular\", lower = 0.8, upper = 1.2 }", "job.toml:4:",
       "missing field 'mode'"},
      {"{ key = \"env.mu\", distribution = \"triangular\", lower = -0.1, mode = 0.5, upper = 1.2 }", "job.toml:4:",
       "(env.mu).lower: must be > 0, got -0.1"},
      {"{ key = \"env.mu\", distribution = \"beta\", lower = 0.8, upper = 1.2 }", "job.toml:4:",
       "expected one of \"uniform\", \"normal\", \"lognormal\", \"triangular\", got \"beta\""},
      {"{ key = \"env.mu\", lower = 0.8, upper = 1.2, sd = 0.1 }", "job.toml:4:",
       "(env.mu).sd: not a field of a uniform distribution (it takes lower and upper)"},
      {"{ key = \"gait.gamma\", distribution = \"normal\", mean = 1, sd = 0.1 }", "job.toml:4:", "takes whole numbers"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.parameter);
    const std::string e = parse_error(uncertain(c.parameter));
    EXPECT_HAS(e, c.expect_line);
    EXPECT_HAS(e, c.expect);
  }
  // The [uncertainty] keys under their rules.
  EXPECT_HAS(parse_error("[uncertainty]\nquantiles = [0.5, 0.1]\nparameters = [{ key = \"env.mu\", lower = 0.8, upper = 1.2 }]\n"),
             "job.toml:2:19: uncertainty.quantiles[1]: expected increasing values, got 0.1 after 0.5");
  EXPECT_HAS(parse_error("[uncertainty]\nquantiles = [1.0]\nparameters = [{ key = \"env.mu\", lower = 0.8, upper = 1.2 }]\n"),
             "uncertainty.quantiles[0]: expected a level in (0, 1), got 1");
  EXPECT_HAS(parse_error("[uncertainty]\noutput = \"speed\"\n"), "job.toml:2:10: uncertainty.output: expected one of \"V_exact\"");
  EXPECT_HAS(parse_error("[uncertainty]\nn = 16\n"), "[uncertainty]: expected a non-empty 'parameters' array");
  EXPECT_HAS(parse_error("[solver]\nmode = \"scan\"\n" + uncertain("{ key = \"env.mu\", lower = 0.8, upper = 1.2 }")),
             "V_exact needs solver.mode = \"exact\"");
  // --set names itself.
  try {
    parse_job(uncertain("{ key = \"env.mu\", lower = 0.8, upper = 1.2 }"), "job.toml",
              {"uncertainty.parameters=[{ key = \"env.mu\", distribution = \"normal\", mean = 1, sd = 0 }]"});
    ADD_FAILURE() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_HAS(e.what(), "--set uncertainty.parameters: uncertainty.parameters[0] (env.mu).sd: expected sd > 0");
  }
}

}  // namespace
}  // namespace pw
