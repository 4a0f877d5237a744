// The study tables' keys ([sweep] sampling / points / zip and [sensitivity]) in job files, and
// their enum words; bad input names the file, line and key.
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/job_text.hpp"
#include "tests/support/temp_dir.hpp"
#include "io/job.hpp"
#include "io/points_csv.hpp"

namespace pw {
namespace {

using pw_test::parse_error;  // tests/support/job_text.hpp

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

using pw_test::TempDir;  // tests/support/temp_dir.hpp

TEST(StudySpec, EnumWordsRoundTrip) {
  for (auto w : words<SamplingMethod>()) EXPECT_EQ(word(*from_word<SamplingMethod>(w)), w);
  for (auto w : words<SobolScramble>()) EXPECT_EQ(word(*from_word<SobolScramble>(w)), w);
  for (auto w : words<SensitivityMethod>()) EXPECT_EQ(word(*from_word<SensitivityMethod>(w)), w);
  for (auto w : words<DistributionKind>()) EXPECT_EQ(word(*from_word<DistributionKind>(w)), w);
  EXPECT_FALSE(from_word<SamplingMethod>("Sobol"));
  EXPECT_EQ(word(DistributionKind::Lognormal), "lognormal");
}

TEST(StudySpec, SampledSweep) {
  const Job job = parse_job(R"(
[sweep]
sampling = { method = "lhs", n = 64, seed = 7 }
axes = [ { key = "gait.s", lower = 0.05, upper = 0.45 }, { key = "gait.x2[1]", lower = -0.1, upper = 0.1 } ]
)", "job.toml");
  ASSERT_TRUE(job.sweep.sampling);
  EXPECT_FALSE(job.sweep.is_grid());
  EXPECT_EQ(job.sweep.sampling->method, SamplingMethod::Lhs);
  EXPECT_EQ(job.sweep.sampling->n, 64u);
  EXPECT_EQ(job.sweep.sampling->seed, 7u);
  ASSERT_EQ(job.sweep.bounded.size(), 2u);
  EXPECT_EQ(job.sweep.bounded[1].key, "gait.x2[1]");
  EXPECT_EQ(job.sweep.bounded[0].upper, 0.45);
  EXPECT_TRUE(job.sweep.axes.empty());
}

TEST(StudySpec, SampledSweepErrorsNameFileLineAndKey) {
  const std::string head = "[sweep]\nsampling = { method = \"sobol\", n = 16 }\n";
  auto e = parse_error(head + "axes = [ { key = \"gait.s\", lower = 0.3, upper = 0.3 } ]\n");
  EXPECT_HAS(e, "job.toml:3:");
  EXPECT_HAS(e, "gait.s");
  EXPECT_HAS(e, "lower < upper");
  e = parse_error(head + "axes = [ { key = \"gait.ss\", lower = 0.1, upper = 0.3 } ]\n");
  EXPECT_HAS(e, "job.toml:3:");
  EXPECT_HAS(e, "unknown parameter 'gait.ss'");
  EXPECT_HAS(e, "did you mean 'gait.s'");
  e = parse_error("[sweep]\nsampling = { method = \"sobol\", n = 1 }\naxes = [ { key = \"gait.s\", lower = 0.1, upper = 0.3 } ]\n");
  EXPECT_HAS(e, "job.toml:2:");
  EXPECT_HAS(e, "sweep.sampling.n");
  EXPECT_HAS(e, "expected an integer in [2, 10^8], got 1");
  e = parse_error("[sweep]\nsampling = { method = \"halton\", n = 8 }\n");
  EXPECT_HAS(e, "expected one of \"sobol\", \"lhs\", \"random\"");
  e = parse_error("[sweep]\nsampling = { method = \"lhs\", n = 8, scramble = \"none\" }\n");
  EXPECT_HAS(e, "only method = \"sobol\"");
  e = parse_error("[sweep]\naxes = [ { key = \"gait.s\", lower = 0.1, upper = 0.3 } ]\n");
  EXPECT_HAS(e, "add [sweep] sampling");
  e = parse_error(head + "axes = [ { key = \"gait.s\", values = [0.1] } ]\n");
  EXPECT_HAS(e, "every axis is { key, lower, upper }");
  e = parse_error(head + "axes = [ { key = \"solver.samples\", lower = 10, upper = 20 } ]\n");
  EXPECT_HAS(e, "whole numbers");
  e = parse_error(head + "axes = [ { key = \"gait.s\", lower = -0.1, upper = 0.3 } ]\n");
  EXPECT_HAS(e, "gait.s");
  EXPECT_HAS(e, "lower");
}

TEST(StudySpec, PointsCsvRelativeToJobFile) {
  TempDir dir("pw_study_");
  dir.write("designs.csv", "# designs\nrobot.l2, gait.s\n0.20, 0.1\n\n0.21,0.12\n");
  const std::string job_path = dir.write("job.toml", "[sweep]\npoints = \"designs.csv\"\n");
  const Job job = load_job(job_path);
  ASSERT_TRUE(job.sweep.points);
  const PointList& p = *job.sweep.points;
  EXPECT_EQ(p.keys, (std::vector<std::string>{"robot.l2", "gait.s"}));
  EXPECT_EQ(p.values, (std::vector<double>{0.20, 0.1, 0.21, 0.12}));
  EXPECT_EQ(p.size(), 2u);
  EXPECT_EQ(p.source, "designs.csv");
  // The CSV's designs are part of the job's fingerprint.
  const auto fp = job_fingerprint(job);
  dir.write("designs.csv", "robot.l2, gait.s\n0.20, 0.1\n0.21,0.13\n");
  EXPECT_NE(job_fingerprint(load_job(job_path)), fp);
}

TEST(StudySpec, InlinePointsRefuseAnotherKey) {
  const auto e = parse_error(R"([sweep]
points = [ { robot.l2 = 0.2, gait.s = 0.1 }, { "gait.x2[1]" = 0.0, robot.l2 = 0.2 } ]
)");
  EXPECT_HAS(e, "job.toml:2:");
  EXPECT_HAS(e, "missing 'gait.s'");
}

TEST(StudySpec, InlinePointsAcceptsAnyOrderOfTheSameKeys) {
  const Job job = parse_job(R"(
[sweep]
points = [ { robot.l2 = 0.2, gait.s = 0.1 }, { gait.s = 0.12, robot.l2 = 0.21 } ]
)", "job.toml");
  ASSERT_TRUE(job.sweep.points);
  EXPECT_EQ(job.sweep.points->keys, (std::vector<std::string>{"robot.l2", "gait.s"}));
  EXPECT_EQ(job.sweep.points->values, (std::vector<double>{0.2, 0.1, 0.21, 0.12}));
  auto e = parse_error("[sweep]\npoints = [ { robot.l2 = 0.2 }, { robot.l2 = 0.2, gait.s = 0.1 } ]\n");
  EXPECT_HAS(e, "job.toml:2:");
  EXPECT_HAS(e, "same keys");
  e = parse_error("[sweep]\npoints = [ { robot.l22 = 0.2 } ]\n");
  EXPECT_HAS(e, "unknown parameter 'robot.l22'");
  e = parse_error("[sweep]\npoints = [ { robot.l2 = \"x\" } ]\n");
  EXPECT_HAS(e, "sweep.points[0].robot.l2");
  e = parse_error("[sweep]\npoints = [ { robot.l2 = 0.2 } ]\naxes = [ { key = \"gait.s\", values = [0.1] } ]\n");
  EXPECT_HAS(e, "cannot be combined");
}

TEST(StudySpec, Zip) {
  const Job job = parse_job(R"(
[sweep]
axes = [ { key = "gait.s", values = [0.1, 0.2, 0.3] } ]
zip = [ { key = "robot.l1", values = [0.17, 0.18] }, { key = "robot.l2", values = [0.15, 0.16] } ]
)", "job.toml");
  ASSERT_EQ(job.sweep.zip.size(), 2u);
  EXPECT_TRUE(job.sweep.is_grid());
  EXPECT_EQ(job.sweep.zip[1].values, (std::vector<double>{0.15, 0.16}));
  auto e = parse_error("[sweep]\nzip = [ { key = \"robot.l1\", values = [0.17, 0.18] }, { key = \"robot.l2\", values = [0.15] } ]\n");
  EXPECT_HAS(e, "job.toml:2:");
  EXPECT_HAS(e, "robot.l2");
  EXPECT_HAS(e, "expected 2 values");
  e = parse_error("[sweep]\naxes = [ { key = \"robot.l1\", values = [0.1] } ]\n"
                  "zip = [ { key = \"robot.l1\", values = [0.17] }, { key = \"robot.l2\", values = [0.15] } ]\n");
  EXPECT_HAS(e, "overlaps axis 'robot.l1'");
}

TEST(StudySpec, SensitivityTable) {
  const Job job = parse_job(R"(
[sensitivity]
method = "morris"
n = 50
seed = 3
bootstrap = 200
levels = 6
output = "V_feasible"
parameters = [ { key = "robot.l2", lower = 0.12, upper = 0.2 }, { key = "pipe.roll", lower = -0.7, upper = 0.7 } ]
)", "job.toml");
  const auto& s = job.sensitivity;
  EXPECT_TRUE(s.present);
  EXPECT_EQ(s.method, SensitivityMethod::Morris);
  EXPECT_EQ(s.n, 50u);
  EXPECT_EQ(s.levels, 6);
  EXPECT_EQ(s.output, "V_feasible");
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[1].lower, -0.7);
  const Job dflt = parse_job("[sensitivity]\nparameters = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n", "job.toml");
  EXPECT_EQ(dflt.sensitivity.method, SensitivityMethod::Sobol);
  EXPECT_EQ(dflt.sensitivity.output, "V");

  auto e = parse_error("[sensitivity]\nn = 1\n");
  EXPECT_HAS(e, "job.toml:2:");
  EXPECT_HAS(e, "sensitivity.n");
  e = parse_error("[sensitivity]\nmethod = \"fast\"\n");
  EXPECT_HAS(e, "expected one of \"sobol\", \"morris\"");
  e = parse_error("[sensitivity]\noutput = \"speed\"\n");
  EXPECT_HAS(e, "expected one of \"V_exact\", \"V\", \"V_feasible\", \"V_exact_feasible\", \"feasible\"");
  e = parse_error("[sensitivity]\nmethod = \"sobol\"\n");
  EXPECT_HAS(e, "non-empty 'parameters'");
  e = parse_error("[sensitivity]\nparameters = [ { key = \"pipe.roll\", lower = 0.7, upper = -0.7 } ]\n");
  EXPECT_HAS(e, "job.toml:2:");
  EXPECT_HAS(e, "pipe.roll");
  EXPECT_HAS(e, "lower < upper");
  e = parse_error("[sensitivity]\nparameters = [ { key = \"pipe.rol\", lower = 0, upper = 1 } ]\n");
  EXPECT_HAS(e, "unknown parameter 'pipe.rol'");
  e = parse_error("[sensitivity]\nparameters = [ { key = \"gait.x2\", lower = 0, upper = 0.1 }, { key = \"gait.x2[1]\", lower = 0, upper = 0.1 } ]\n");
  EXPECT_HAS(e, "overlaps");
  e = parse_error("[sensitivity]\nlevels = 5\n");
  EXPECT_HAS(e, "even");
  e = parse_error("[sensitivity]\nsamples = 5\n");
  EXPECT_HAS(e, "unknown key");
}

}  // namespace
}  // namespace pw

namespace pw {
namespace {

TEST(StudySpec, StudySettingsAreInTheFingerprint) {
  const std::string base = "[sensitivity]\nn = 64\nparameters = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n";
  const auto fp = job_fingerprint(parse_job(base, "a.toml"));
  EXPECT_EQ(job_fingerprint(parse_job("# a comment\n" + base, "b.toml")), fp);
  EXPECT_NE(job_fingerprint(parse_job(base, "a.toml", {"sensitivity.n=128"})), fp);
  EXPECT_NE(job_fingerprint(parse_job(base, "a.toml", {"sensitivity.seed=1"})), fp);
  EXPECT_NE(job_fingerprint(parse_job(base, "a.toml", {"sensitivity.parameters=[{key=\"gait.s\",lower=0.1,upper=0.3}]"})), fp);
  const std::string sampled =
      "[sweep]\nsampling = { method = \"lhs\", n = 8, seed = 1 }\naxes = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n";
  const auto fs = job_fingerprint(parse_job(sampled, "s.toml"));
  EXPECT_NE(job_fingerprint(parse_job(sampled, "s.toml", {"sweep.sampling={method=\"lhs\",n=8,seed=2}"})), fs);
  EXPECT_NE(job_fingerprint(parse_job(sampled, "s.toml", {"sweep.sampling={method=\"random\",n=8,seed=1}"})), fs);
  const std::string zipped = "[sweep]\nzip = [ { key = \"robot.l1\", values = [0.17, 0.18] }, { key = \"robot.l2\", values = [0.15, 0.16] } ]\n";
  EXPECT_NE(job_fingerprint(parse_job(zipped, "z.toml")),
            job_fingerprint(parse_job(zipped, "z.toml", {"sweep.zip=[{key=\"robot.l1\",values=[0.17,0.18]},{key=\"robot.l2\",values=[0.15,0.17]}]"})));
}

}  // namespace
}  // namespace pw

namespace pw {
namespace {

// What follows "KEY: " in a parse error.
std::string said_after(const std::string& message, const std::string& key) {
  const auto at = message.find(key + ": ");
  return at == std::string::npos ? "(no '" + key + ": ' in) " + message : message.substr(at + key.size() + 2);
}

// The study tables (io/study_spec.cpp) and the job parser (io/job.cpp) read values with one set of
// readers (io/toml_read.hpp): the same mistake gets the same words, whichever table it is in.
TEST(StudySpec, TheStudyTablesSayWhatTheJobParserSaysForTheSameMistake) {
  for (const std::string bad : {"1979-05-27", "07:32:00", "1979-05-27T07:32:00Z", "\"x\"", "2.5", "true", "[1]", "{ a = 1 }"}) {
    SCOPED_TRACE(bad);
    // An integer in [1, 2^30] (job) and an even integer in [2, 1000] (study): each says its rule,
    // then the same words for what it got.
    const std::string job_int = said_after(parse_error("[output]\nbest = " + bad + "\n"), "output.best");
    const std::string study_int = said_after(parse_error("[sensitivity]\nlevels = " + bad + "\n"), "sensitivity.levels");
    ASSERT_EQ(job_int.rfind("expected an integer in [1, 2^30], got ", 0), 0u) << job_int;
    EXPECT_EQ("expected an even integer in [2, 1000]" + job_int.substr(job_int.find(", got")), study_int);
    // A number.
    if (bad != "2.5") {
      EXPECT_EQ(said_after(parse_error("[optimize]\nxtol_rel = " + bad + "\n"), "optimize.xtol_rel"),
                said_after(parse_error("[sensitivity]\nconfidence = " + bad + "\n"), "sensitivity.confidence"));
    }
    // A string (a word).
    if (bad != "\"x\"") {
      EXPECT_EQ(said_after(parse_error("[output]\ncompression = " + bad + "\n"), "output.compression"),
                said_after(parse_error("[sensitivity]\nmethod = " + bad + "\n"), "sensitivity.method"));
    }
  }
  // Dates name their type in both (the study tables said "got another type").
  EXPECT_HAS(parse_error("[sensitivity]\nseed = 1979-05-27\n"), "sensitivity.seed: expected an integer >= 0, got a date");
  EXPECT_HAS(parse_error("[sensitivity]\nbootstrap = 07:32:00\n"), "expected 0 or an integer in [2, 10^6], got a time");
}

}  // namespace
}  // namespace pw
