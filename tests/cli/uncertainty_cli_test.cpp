// `pipewalker uncertainty` end to end, and distributions in every sampled study: bad distribution
// parameters exit 2 naming the file, line and key with nothing written; the JSON shape and -j
// independence; kill -9 at the test hooks (after a chunk, in the analysis) and --resume, and
// shards merged, give the uninterrupted file; sampled sweeps follow their distributions; one job
// holds a sweep, a sensitivity and an uncertainty study; the sensitivity of a nearly constant
// V_exact (the refined optimum under mass tolerances) agrees with a fine-grid decomposition; and
// the propagation of configs/questions/how-sure.toml agrees with a plain Monte Carlo of 10^6
// designs of the same inputs.
#include <signal.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/job.hpp"
#include "sweep/quantile_transform.hpp"
#include "sweep/study_output.hpp"
#include "sweep/uncertainty.hpp"
#include "tests/support/cli_support.hpp"
#include "tests/support/h5_dump.hpp"
#include "tests/support/h5_read.hpp"

namespace {

namespace fs = std::filesystem;
using pw_test::expect_same_datasets;
using pw_test::run_pipewalker;

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

class UncertaintyCli : public pw_test::ScratchTest {
 protected:
  UncertaintyCli() : ScratchTest("pw_uncertainty_cli_") {}
  pw_test::CliResult run(const std::string& args) const { return run_pipewalker(dir_, args, dir_); }
  std::vector<double> doubles(const std::string& file, const std::string& name) const {
    auto f = pw::h5::open_file(file);
    return pw::h5::read_all<double>(f, name);
  }
  std::vector<std::int8_t> codes(const std::string& file, const std::string& name) const {
    auto f = pw::h5::open_file(file);
    return pw::h5::read_all<std::int8_t>(f, name);
  }
};

// Example 1 under tolerances: link lengths, masses, friction (the inputs of how-sure.toml).
const char* kExample1Inputs = R"([
  { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.0003333333333333333, truncate = 3 },
  { key = "robot.l2", distribution = "normal", mean = 0.15, sd = 0.0003333333333333333, truncate = 3 },
  { key = "mass.m", distribution = "normal", mean = 5.0, sd = 0.08333333333333333, truncate = 3 },
  { key = "mass.m1", distribution = "normal", mean = 1.0, sd = 0.016666666666666666, truncate = 3 },
  { key = "mass.m2", distribution = "normal", mean = 1.0, sd = 0.016666666666666666, truncate = 3 },
  { key = "env.mu", lower = 0.8, upper = 1.2 },
])";

// Wide enough that some designs cannot walk (l2 long against the pipe): P(walks) < 1.
const char* kWide = R"([uncertainty]
n = 2048
seed = 9
thresholds = [0.05, 0.079]
quantiles = [0.05, 0.5, 0.95]
parameters = [
  { key = "robot.l2", distribution = "triangular", lower = 0.13, mode = 0.2, upper = 0.26 },
  { key = "gait.x2", distribution = "normal", mean = 0.08, sd = 0.02, lower = -0.05, upper = 0.2 },
  { key = "mass.m", distribution = "lognormal", median = 5, log_sd = 0.1 },
]
)";

TEST_F(UncertaintyCli, BadDistributionParametersExit2NamingTheKeyAndLine) {
  struct Case {
    std::string command, text, expect;
  };
  const std::string head = "[uncertainty]\nn = 64\nparameters = [\n";
  const std::vector<Case> cases = {
      {"uncertainty", head + "  { key = \"robot.l1\", distribution = \"normal\", mean = 0.15, sd = 0 },\n]\n",
       "bad.toml:4:66: uncertainty.parameters[0] (robot.l1).sd: expected sd > 0, got 0"},
      {"uncertainty", head + "  { key = \"env.mu\", lower = 1.2, upper = 0.8 },\n]\n",
       "bad.toml:4:3: uncertainty.parameters[0] (env.mu): expected lower < upper"},
      {"uncertainty", head + "  { key = \"env.mu\", distribution = \"triangular\", lower = 0.8, mode = 1.5, upper = 1.2 },\n]\n",
       "bad.toml:4:"},
      {"uncertainty", head + "  { key = \"mass.m\", distribution = \"lognormal\", median = -5, log_sd = 0.1 },\n]\n",
       "(mass.m).median: expected median > 0, got -5"},
      {"uncertainty", head + "  { key = \"robot.l1\", distribution = \"normal\", mean = 0.01, sd = 0.01 },\n]\n",
       "'robot.l1' must be > 0"},
      {"sensitivity", "[sensitivity]\nparameters = [ { key = \"gait.s\", distribution = \"normal\", mean = 0.3, sd = -1 } ]\n",
       "bad.toml:2:"},
      {"sweep",
       "[sweep]\nsampling = { method = \"lhs\", n = 8 }\naxes = [ { key = \"env.mu\", distribution = \"normal\", mean = 1, "
       "sd = 0.1, truncate = 3, upper = 1.1 } ]\n",
       "bad.toml:3:"},
      {"uncertainty", "[uncertainty]\nthresholds = [0.08, 0.079]\nparameters = [ { key = \"env.mu\", lower = 0.8, upper = 1.2 } ]\n",
       "bad.toml:2:21: uncertainty.thresholds[1]: expected increasing values"},
      {"uncertainty", "[gait]\ns = 0.3\n", "no [uncertainty] table"},
      {"uncertainty", "[uncertainty]\nparameters = [ { key = \"env.mu\", lower = 0.8, upper = 1.2 } ]\n",
       ""},  // valid: but --set of a parameter would be ignored (below)
  };
  for (const auto& c : cases) {
    if (c.expect.empty()) continue;
    const std::string job = write("bad.toml", c.text);
    const auto r = run(c.command + " bad.toml -o bad.h5");
    EXPECT_EQ(r.code, 2) << c.text << r.err;
    EXPECT_HAS(r.err, c.expect);
    EXPECT_FALSE(fs::exists(path("bad.h5"))) << c.text;
    EXPECT_FALSE(fs::exists(path("bad.h5.chunks"))) << c.text;
  }
  write("ok.toml", cases.back().text);
  const auto r = run("uncertainty ok.toml -o ok.h5 --set env.mu=0.9");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.err, "--set env.mu: 'env.mu' is a [uncertainty] parameter");
  EXPECT_FALSE(fs::exists(path("ok.h5")));
}

TEST_F(UncertaintyCli, JsonShapeAndThreadIndependence) {
  write("wide.toml", kWide);
  const auto one = run("uncertainty wide.toml --json -q -j 1 -o a.h5");
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = run("uncertainty wide.toml --json -q -j 2 -o b.h5");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  expect_same_datasets(path("a.h5"), path("b.h5"));
  const auto j = nlohmann::ordered_json::parse(one.out);
  EXPECT_EQ(j["output"], "V_exact");
  EXPECT_EQ(j["n"], 2048);
  for (const char* k : {"P_walk", "mean", "std"}) {
    ASSERT_TRUE(j[k]["value"].is_number()) << k;
    ASSERT_EQ(j[k]["interval"].size(), 2u) << k;
    EXPECT_LE(j[k]["interval"][0].get<double>(), j[k]["value"].get<double>()) << k;
    EXPECT_GE(j[k]["interval"][1].get<double>(), j[k]["value"].get<double>()) << k;
  }
  const double p_walk = j["P_walk"]["value"];
  EXPECT_GT(p_walk, 0.3);
  EXPECT_LT(p_walk, 0.99);
  ASSERT_EQ(j["quantiles"].size(), 3u);
  for (const char* q : {"0.05", "0.5", "0.95"}) EXPECT_TRUE(j["quantiles"][q]["value"].is_number()) << q;
  EXPECT_TRUE(j["exceedance"]["0.079"]["value"].is_number());
  EXPECT_GE(j["exceedance"]["0.05"]["value"].get<double>(), j["exceedance"]["0.079"]["value"].get<double>());
  EXPECT_LE(j["exceedance"]["0.05"]["value"].get<double>(), p_walk);  // a design that cannot walk reaches nothing
  // Designs that cannot walk share a long l2 (the foot cannot reach past the pipe): named.
  ASSERT_TRUE(j["failing"].contains("robot.l2")) << one.out;
  EXPECT_EQ(j["failing"].begin().key(), "robot.l2");
  EXPECT_GT(j["failing"]["robot.l2"]["ks"].get<double>(), j["failing"]["robot.l2"]["critical"].get<double>());
  EXPECT_EQ(j["parameters"]["robot.l2"]["distribution"], "triangular");
  // The figures are the file's samples': P(walks) and the 0.5-quantile recomputed here.
  const auto V = doubles(path("a.h5"), "V"), Ve = doubles(path("a.h5"), "V_exact");
  const auto status = codes(path("a.h5"), "status");
  std::vector<double> y(V.size());
  std::size_t walking = 0;
  for (std::size_t i = 0; i < V.size(); ++i) {
    const bool w = pw::walks(status[i], V[i]);
    walking += w;
    y[i] = w ? Ve[i] : 0.0;
  }
  EXPECT_DOUBLE_EQ(p_walk, double(walking) / double(V.size()));
  std::sort(y.begin(), y.end());
  EXPECT_DOUBLE_EQ(j["quantiles"]["0.5"]["value"].get<double>(), pw::sample_quantile(y, 0.5));
  // The text report names the same.
  const auto text = run("uncertainty wide.toml -q -o a.h5 --resume");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_HAS(text.out, "P(walks)");
  EXPECT_HAS(text.out, "P(V_exact >= 0.079)");
  EXPECT_HAS(text.out, "cannot walk");
  EXPECT_HAS(text.out, "robot.l2");
  // The /uncertainty group is the JSON's.
  auto f = pw::h5::open_file(path("a.h5"));
  EXPECT_EQ(pw_test::attr_string(f, "design_set"), "uncertainty");
  const auto value = pw_test::read_doubles(f, "uncertainty/statistic_value");
  ASSERT_EQ(value.size(), 3u);
  EXPECT_EQ(value[0], p_walk);
  EXPECT_EQ(pw_test::read_doubles(f, "uncertainty/exceedance")[1], j["exceedance"]["0.079"]["value"].get<double>());
}

// kill -9 at the test hooks (an environment variable only tests set), then --resume: the file
// and the figures of the uninterrupted run, bit for bit. Shards merged give the same file.
TEST_F(UncertaintyCli, Kill9AtTheTestHooksThenResumeGivesTheUninterruptedResult) {
  std::string text = kWide;
  text.replace(text.find("n = 2048"), 8, "n = 9000");  // 3 chunks and a part
  write("u.toml", text);
  const auto ref = run("uncertainty u.toml --json -q -j 2 -o ref.h5");
  ASSERT_EQ(ref.code, 0) << ref.err;
  for (const std::string at : {"after-chunk=1", "after-chunk=2", "after-analysis=1"}) {
    SCOPED_TRACE(at);
    const std::string out = path("k-" + at.substr(0, at.find('=')) + at.substr(at.find('=') + 1) + ".h5");
    const std::string hook = "kill-" + at;
    ::setenv("PIPEWALKER_TEST_HOOK", hook.c_str(), 1);
    const int code = pw_test::wait_code(
        pw_test::start_pipewalker({"uncertainty", "u.toml", "-o", out, "-q", "-j", "2"}, dir_ / "o.txt", dir_ / "e.txt", dir_));
    ::unsetenv("PIPEWALKER_TEST_HOOK");
    ASSERT_EQ(code, 128 + SIGKILL) << pw_test::slurp(dir_ / "e.txt");
    EXPECT_FALSE(fs::exists(out));
    ASSERT_TRUE(fs::exists(out + ".chunks"));
    const auto resumed = run("uncertainty u.toml --json -j 1 --resume -o '" + out + "'");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_HAS(resumed.err, "reused from an earlier run");
    EXPECT_EQ(resumed.out, ref.out);
    expect_same_datasets(path("ref.h5"), out);
    EXPECT_FALSE(fs::exists(out + ".chunks"));
    // Nothing of the killed run is left behind (its part file was removed).
    for (const auto& e : fs::directory_iterator(dir_)) EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos);
  }
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string sh = "s" + std::to_string(k) + ".h5";
    const auto r = run("uncertainty u.toml -q --shard " + std::to_string(k) + "/3 -o " + sh);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_HAS(r.out, "shard " + std::to_string(k) + "/3");
    shards += " " + sh;
  }
  ASSERT_EQ(run("merge m.h5" + shards).code, 0);
  expect_same_datasets(path("ref.h5"), path("m.h5"));
  const auto merged = run("uncertainty u.toml --json --resume -o m.h5");
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_EQ(merged.out, ref.out);
}

// A sampled sweep with distributions: the stored values follow them (mean, sd, every value inside
// the cut), compared with the cut distributions' closed forms.
TEST_F(UncertaintyCli, SampledSweepsFollowTheirDistributions) {
  write("s.toml", R"([sweep]
sampling = { method = "lhs", n = 8192, seed = 21 }
axes = [ { key = "robot.l1", distribution = "normal", mean = 0.15, sd = 0.001, truncate = 2 },
         { key = "mass.m", distribution = "lognormal", mean = 5.0, sd = 0.5, upper = 6.0 },
         { key = "env.mu", distribution = "triangular", lower = 0.8, mode = 0.9, upper = 1.2 } ]
)");
  const auto r = run("sweep s.toml -q -o s.h5");
  ASSERT_EQ(r.code, 0) << r.err;
  const pw::Job job = pw::load_job(path("s.toml"));
  ASSERT_EQ(job.sweep.bounded.size(), 3u);
  for (const auto& p : job.sweep.bounded) {
    SCOPED_TRACE(p.key);
    const auto v = doubles(path("s.h5"), p.key);
    ASSERT_EQ(v.size(), 8192u);
    const double m = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    double s2 = 0;
    for (double x : v) s2 += (x - m) * (x - m);
    const double sd = std::sqrt(s2 / double(v.size() - 1));
    EXPECT_NEAR(m, pw::mean_of(p), 3 * pw::sd_of(p) / std::sqrt(8192.0));
    EXPECT_NEAR(sd, pw::sd_of(p), 0.02 * pw::sd_of(p));
    EXPECT_GE(*std::min_element(v.begin(), v.end()), p.lower);
    EXPECT_LE(*std::max_element(v.begin(), v.end()), p.upper);
  }
  // The cuts: normal at mean +- 2 sd, lognormal's upper end where it was given.
  const auto l1 = doubles(path("s.h5"), "robot.l1"), m = doubles(path("s.h5"), "mass.m");
  EXPECT_GT(*std::min_element(l1.begin(), l1.end()), 0.148 - 1e-15);
  EXPECT_LT(*std::min_element(l1.begin(), l1.end()), 0.148 + 2e-5);
  EXPECT_LT(*std::max_element(m.begin(), m.end()), 6.0 + 1e-12);
  EXPECT_GT(*std::max_element(m.begin(), m.end()), 6.0 - 1e-3);
}

// One job, three studies, each run by its command into its own file; the chunks of one are never
// taken for another's.
TEST_F(UncertaintyCli, OneJobHoldsASweepASensitivityAndAnUncertaintyStudy) {
  write("three.toml", R"([sweep]
axes = [ { key = "gait.s", values = [0.2, 0.3] } ]
[sensitivity]
n = 32
bootstrap = 20
output = "V_exact"
[uncertainty]
n = 64
parameters = [ { key = "env.mu", lower = 0.8, upper = 1.2 }, { key = "robot.l2", distribution = "normal", mean = 0.15, sd = 0.001, truncate = 3 } ]
)");
  ASSERT_EQ(run("sweep three.toml -q").code, 0);
  ASSERT_EQ(run("sensitivity three.toml -q").code, 0);
  ASSERT_EQ(run("uncertainty three.toml -q").code, 0);
  EXPECT_TRUE(fs::exists(path("results/three.h5")));
  EXPECT_TRUE(fs::exists(path("results/three.sensitivity.h5")));
  EXPECT_TRUE(fs::exists(path("results/three.uncertainty.h5")));
  EXPECT_EQ(pw_test::dims_of(pw::h5::open_file(path("results/three.h5")), "V"), (std::vector<hsize_t>{2}));
  EXPECT_EQ(pw_test::dims_of(pw::h5::open_file(path("results/three.sensitivity.h5")), "V"), (std::vector<hsize_t>{32 * 4}));
  EXPECT_EQ(pw_test::dims_of(pw::h5::open_file(path("results/three.uncertainty.h5")), "V"), (std::vector<hsize_t>{64}));
  // The sensitivity took the uncertainty's inputs, distributions included.
  const auto s = run("sensitivity three.toml --json --resume");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(nlohmann::json::parse(s.out)["parameters"]["robot.l2"]["distribution"], "normal");
  // Another study's file is not this study's, even of the same job.
  const auto wrong = run("uncertainty three.toml --resume -o results/three.sensitivity.h5");
  EXPECT_EQ(wrong.code, 2) << wrong.err;
  const auto sweep = run("sweep three.toml --resume -o results/three.uncertainty.h5");
  EXPECT_EQ(sweep.code, 2) << sweep.err;
}

// The refined optimum (configs/paper/optimum.toml's result) with link masses +- 5 %: V_exact is
// nearly constant (sd 3e-6 m/s against 0.259 m/s: it drops only where both masses are high).
// Its Sobol indices agree with the variance decomposition of a 150 x 150 midpoint grid to 0.06;
// V (rounded to dv) is constant there up to floating-point rounding, and is said to be.
TEST_F(UncertaintyCli, SensitivityOfANearlyConstantVExactAgreesWithAFineGrid) {
  const std::string design = "[robot]\nl2 = 0.25\n[gait]\ns = 0.1451\nx2 = 0.149\n";
  write("s.toml", design + R"([sensitivity]
n = 4096
seed = 3
output = "V_exact"
parameters = [ { key = "mass.m1", lower = 0.95, upper = 1.05 }, { key = "mass.m2", lower = 0.95, upper = 1.05 } ]
)");
  const int G = 150;
  std::string values;
  for (int i = 0; i < G; ++i) values += (i ? ", " : "") + pw_test::g17(0.95 + 0.1 * (i + 0.5) / G);
  write("g.toml", design + "[sweep]\naxes = [ { key = \"mass.m1\", values = [" + values + "] }, { key = \"mass.m2\", values = [" +
                      values + "] } ]\n");
  const auto sens = run("sensitivity s.toml --json -q -o s.h5");
  ASSERT_EQ(sens.code, 0) << sens.err;
  ASSERT_EQ(run("sweep g.toml -q -o g.h5").code, 0);
  const auto v = doubles(path("g.h5"), "V_exact");  // (m1, m2)
  ASSERT_EQ(v.size(), std::size_t(G * G));
  const double mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  double var = 0;
  for (double x : v) var += (x - mean) * (x - mean);
  var /= double(v.size());
  EXPECT_LT(std::sqrt(var), 1e-4 * mean);  // nearly constant
  double S1[2] = {0, 0}, ST[2] = {0, 0};
  for (int axis = 0; axis < 2; ++axis) {
    for (int a = 0; a < G; ++a) {  // a: the value of this parameter (S1) / of the other (ST)
      double cm = 0, m = 0, m2 = 0;
      for (int b = 0; b < G; ++b) {
        cm += v[std::size_t(axis == 0 ? a * G + b : b * G + a)] - mean;
        const double w = v[std::size_t(axis == 0 ? b * G + a : a * G + b)] - mean;  // this parameter varies
        m += w;
        m2 += w * w;
      }
      S1[axis] += (cm / G) * (cm / G) / G;
      ST[axis] += (m2 / G - (m / G) * (m / G)) / G;
    }
    S1[axis] /= var;
    ST[axis] /= var;
  }
  const auto j = nlohmann::json::parse(sens.out);
  const char* keys[] = {"mass.m1", "mass.m2"};
  for (int i = 0; i < 2; ++i) {
    const double s1 = j["parameters"][keys[i]]["S1"], st = j["parameters"][keys[i]]["ST"];
    std::printf("%s: S1 %.4f (grid %.4f), ST %.4f (grid %.4f)\n", keys[i], s1, S1[i], st, ST[i]);
    EXPECT_NEAR(s1, S1[i], 0.06) << keys[i];
    EXPECT_NEAR(st, ST[i], 0.06) << keys[i];
  }
  EXPECT_TRUE(j["notes"].empty());
  // V there is 0.259 up to floating-point rounding: no indices, and a message that says why.
  const auto rounded = run("sensitivity s.toml -q -o v.h5 --set 'sensitivity.output=\"V\"'");
  EXPECT_EQ(rounded.code, 2);
  EXPECT_HAS(rounded.err, "varies only at the level of floating-point rounding");
  EXPECT_FALSE(fs::exists(path("v.h5")));          // no output without its analysis,
  EXPECT_TRUE(fs::exists(path("v.h5.chunks")));    // but the designs' results are kept
  EXPECT_HAS(rounded.err, "--resume reads them again without computing");
}

// configs/questions/how-sure.toml's propagation (n = 65536 scrambled Sobol designs) against a
// plain Monte Carlo of 10^6 random designs of the same inputs: the quantiles of V_exact to
// 3e-5 m/s, P(walks) and P(V_exact >= 0.079) to 0.01.
TEST_F(UncertaintyCli, PropagationAgreesWithAPlainMonteCarloOfAMillionDesigns) {
  const std::string config = std::string(PIPEWALKER_SOURCE_DIR) + "/configs/questions/how-sure.toml";
  const pw::Job how_sure = pw::load_job(config);
  // The Monte Carlo's inputs are the job's, parameter for parameter.
  write("mc.toml", std::string("[sweep]\nsampling = { method = \"random\", n = 1000000, seed = 20 }\naxes = ") +
                       kExample1Inputs + "\n");
  const pw::Job mc_job = pw::load_job(path("mc.toml"));
  ASSERT_EQ(how_sure.uncertainty.parameters.size(), mc_job.sweep.bounded.size());
  for (std::size_t i = 0; i < mc_job.sweep.bounded.size(); ++i) {
    const auto &a = how_sure.uncertainty.parameters[i], &b = mc_job.sweep.bounded[i];
    EXPECT_EQ(a.key, b.key);
    EXPECT_EQ(a.lower, b.lower) << a.key;
    EXPECT_EQ(a.upper, b.upper) << a.key;
    EXPECT_EQ(a.distribution.kind, b.distribution.kind) << a.key;
    EXPECT_TRUE(a.distribution.sd == b.distribution.sd || (std::isnan(a.distribution.sd) && std::isnan(b.distribution.sd)));
  }
  ASSERT_EQ(how_sure.uncertainty.n, 65536u);
  const auto u = run("uncertainty '" + config + "' --json -q -o u.h5");
  ASSERT_EQ(u.code, 0) << u.err;
  const auto mc = run("sweep mc.toml -q -o mc.h5");
  ASSERT_EQ(mc.code, 0) << mc.err;
  const auto V = doubles(path("mc.h5"), "V"), Ve = doubles(path("mc.h5"), "V_exact");
  const auto status = codes(path("mc.h5"), "status");
  std::vector<double> y(V.size());
  std::size_t walking = 0, reach = 0;
  for (std::size_t i = 0; i < V.size(); ++i) {
    const bool w = pw::walks(status[i], V[i]);
    walking += w;
    y[i] = w ? Ve[i] : 0.0;
    reach += y[i] >= 0.079;
  }
  std::sort(y.begin(), y.end());
  const auto j = nlohmann::json::parse(u.out);
  const double n = double(y.size()), walked = double(walking), reached = double(reach);
  std::printf("P(walks): %.6f (Monte Carlo %.6f)\n", j["P_walk"]["value"].get<double>(), walked / n);
  EXPECT_NEAR(j["P_walk"]["value"].get<double>(), walked / n, 0.01);
  std::printf("P(V_exact >= 0.079): %.6f (Monte Carlo %.6f)\n", j["exceedance"]["0.079"]["value"].get<double>(), reached / n);
  EXPECT_NEAR(j["exceedance"]["0.079"]["value"].get<double>(), reached / n, 0.01);
  ASSERT_GE(j["quantiles"].size(), 3u);
  for (const auto& [level, q] : j["quantiles"].items()) {
    const double mcq = pw::sample_quantile(y, std::stod(level));
    std::printf("quantile %s: %.8f (Monte Carlo %.8f, difference %.2g m/s)\n", level.c_str(), q["value"].get<double>(), mcq,
                q["value"].get<double>() - mcq);
    EXPECT_NEAR(q["value"].get<double>(), mcq, 3e-5) << level;
  }
}

// output as an expression of outputs and keys (as [optimize]'s objective): 1000 V_exact gives
// 1000 times V_exact's statistics; one naming a key is evaluated on each design's values (here
// V_exact / robot.l2 against the same designs' V_exact and l2 in the file); an unknown name is
// refused with exit 2 naming the key and the line.
TEST_F(UncertaintyCli, AnOutputExpressionOfOutputsAndKeys) {
  write("plain.toml", kWide);
  std::string scaled = kWide;
  scaled.insert(scaled.find("n = 2048"), "output = \"1000 * V_exact\"\n");
  write("scaled.toml", scaled);
  const auto a = run("uncertainty plain.toml --json -q -o plain.h5");
  ASSERT_EQ(a.code, 0) << a.err;
  const auto b = run("uncertainty scaled.toml --json -q -o scaled.h5");
  ASSERT_EQ(b.code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["output"], "1000 * V_exact");
  EXPECT_EQ(jb["P_walk"]["value"], ja["P_walk"]["value"]);
  for (const char* q : {"0.05", "0.5", "0.95"})
    EXPECT_NEAR(jb["quantiles"][q]["value"].get<double>(), 1000 * ja["quantiles"][q]["value"].get<double>(),
                1e-9 * std::abs(1000 * ja["quantiles"][q]["value"].get<double>()))
        << q;
  EXPECT_NEAR(jb["mean"]["value"].get<double>(), 1000 * ja["mean"]["value"].get<double>(),
              1e-9 * 1000 * ja["mean"]["value"].get<double>());

  std::string per_l2 = kWide;
  per_l2.insert(per_l2.find("n = 2048"), "output = \"V_exact / robot.l2\"\nquantiles = [0.5]\n");
  per_l2.replace(per_l2.find("quantiles = [0.05, 0.5, 0.95]"), 29, "");
  write("per_l2.toml", per_l2);
  const auto c = run("uncertainty per_l2.toml --json -q -o per_l2.h5");
  ASSERT_EQ(c.code, 0) << c.err;
  const auto jc = nlohmann::json::parse(c.out);
  const auto f = pw::h5::open_file(path("per_l2.h5"));
  const std::vector<double> Ve = pw_test::read_doubles(f, "V_exact"), l2 = pw_test::read_doubles(f, "robot.l2");
  const std::vector<std::int8_t> status = pw::h5::read_all<std::int8_t>(f, "status");
  const std::vector<double> V = pw_test::read_doubles(f, "V");
  std::vector<double> y;
  for (std::size_t i = 0; i < Ve.size(); ++i) y.push_back(pw::walks(status[i], V[i]) ? Ve[i] / l2[i] : 0.0);
  std::sort(y.begin(), y.end());
  const double h = 0.5 * double(y.size() - 1);  // type 7
  const std::size_t lo = std::size_t(h);
  const double median = y[lo] + (h - double(lo)) * (y[lo + 1] - y[lo]);
  EXPECT_NEAR(jc["quantiles"]["0.5"]["value"].get<double>(), median, 1e-12 * median);

  std::string bad = kWide;
  bad.insert(bad.find("n = 2048"), "output = \"V_exact / robot.l3\"\n");
  write("bad.toml", bad);
  const auto r = run("uncertainty bad.toml -q -o bad.h5");
  EXPECT_EQ(r.code, 2);
  EXPECT_HAS(r.err, "bad.toml:2:");
  EXPECT_HAS(r.err, "unknown name 'robot.l3'");
  EXPECT_FALSE(fs::exists(path("bad.h5")));
}

}  // namespace
