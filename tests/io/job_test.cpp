// Job files: defaults, every key through the parameter table, arrays, overrides, study tables,
// and the error messages (file:line or key, and what was expected).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/support/error_of.hpp"
#include "tests/support/job_text.hpp"
#include "core/parameters.hpp"
#include "io/job.hpp"

namespace pw {
namespace {

using pw_test::error_of;  // tests/support/error_of.hpp

using pw_test::parse_error;  // tests/support/job_text.hpp

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

void expect_design_eq(const Design& x, const Design& y) {
  for (const auto& p : parameter_table()) EXPECT_TRUE(same(p.get(x), p.get(y))) << p.key;
  EXPECT_EQ(x.x2, y.x2);
  EXPECT_EQ(x.gamma, y.gamma);
  EXPECT_EQ(x.a2.has_value(), y.a2.has_value());
  EXPECT_EQ(x.b2.has_value(), y.b2.has_value());
  EXPECT_EQ(x.I2.has_value(), y.I2.has_value());
  EXPECT_EQ(x.lift_rule, y.lift_rule);
  EXPECT_EQ(x.solver.kappa, y.solver.kappa);
  EXPECT_EQ(x.solver.mode, y.solver.mode);
}

std::string base(std::string_view key) { return std::string(key.substr(0, key.find('['))); }

// A value allowed by the row's rule and different from its default.
double other_value(const ParameterSpec& p) {
  switch (p.rule) {
    case ValueRule::Sign: return -1.0;
    case ValueRule::PositiveInteger: return 47.0;  // >= 40: solver.samples must resolve tau1 = 0.025
    case ValueRule::OpenUnitQuarter: return 0.1;
    default: {
      double d = p.get(Design{});
      return std::isnan(d) ? 0.0625 : d * 1.5 + 0.0625;
    }
  }
}

std::string toml_number(const ParameterSpec& p, double v) {
  if (p.rule == ValueRule::Sign || p.rule == ValueRule::PositiveInteger) return std::to_string(static_cast<long long>(v));
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

// Every other row keeps its default (rows of the same array key excepted).
void expect_only_changed(const Design& d, std::string_view key) {
  for (const auto& q : parameter_table()) {
    if (base(q.key) == base(key)) continue;
    EXPECT_TRUE(same(q.get(d), q.get(Design{}))) << "setting " << key << " changed " << q.key;
  }
}

TEST(JobFile, EmptyJobIsThePaperDesign) {
  Job job = parse_job("", "empty.toml");
  expect_design_eq(job.design, Design{});
  EXPECT_FALSE(job.sweep.present());
  EXPECT_FALSE(job.optimize.present);
  EXPECT_EQ(job.output.file, "");
  EXPECT_EQ(job.output.trajectories, TrajectoryOutput::None);
  EXPECT_EQ(job.path, "empty.toml");
}

TEST(JobFile, PaperConfigsLoad) {
  Job ex1 = load_job(PIPEWALKER_SOURCE_DIR "/configs/paper/example1.toml");
  expect_design_eq(ex1.design, Design{});
  EXPECT_FALSE(ex1.text.empty());

  Job printed = load_job(PIPEWALKER_SOURCE_DIR "/configs/paper/as-printed.toml");
  EXPECT_EQ(printed.design.knee.max_speed, 0.682);
  EXPECT_EQ(printed.design.lift_rule, LiftRule::HalfMaxClearance);
  Design expected;
  expected.knee.max_speed = 0.682;
  expected.lift_rule = LiftRule::HalfMaxClearance;
  expect_design_eq(printed.design, expected);
}

TEST(JobFile, EveryKeyInTheFileSetsItsField) {
  for (const auto& p : parameter_table()) {
    if (std::string_view(p.key).find('[') != std::string_view::npos) continue;  // not a TOML key
    double v = other_value(p);
    std::string text = std::string(p.key) + " = " + toml_number(p, v) + "\n";
    Job job = parse_job(text, "job.toml");
    EXPECT_EQ(p.get(job.design), v) << text;
    expect_only_changed(job.design, p.key);
  }
}

TEST(JobFile, EveryKeyThroughSetSetsItsField) {
  for (const auto& p : parameter_table()) {
    double v = other_value(p);
    std::string arg = std::string(p.key) + "=" + toml_number(p, v);
    Job job = parse_job("", "job.toml", {arg});
    EXPECT_EQ(p.get(job.design), v) << arg;
    expect_only_changed(job.design, p.key);
  }
}

TEST(JobFile, TablesAndIntegersWhereFloatsAreExpected) {
  Job job = parse_job(
      "title = \"t\"\n"
      "[robot]\nl2 = 0.2\na = 1\n"
      "[drives.knee]\nmax_speed = 3\n"
      "[solver]\nsamples = 200\nkappa = \"minmax\"\nmode = \"scan\"\n",
      "job.toml");
  EXPECT_EQ(job.design.l2, 0.2);
  EXPECT_EQ(job.design.a, 1.0);
  EXPECT_EQ(job.design.knee.max_speed, 3.0);
  EXPECT_EQ(job.design.solver.samples, 200);
  EXPECT_EQ(job.design.solver.kappa, KappaRule::MinMax);
  EXPECT_EQ(job.design.solver.mode, SpeedMode::Scan);
  Job inline_tables = parse_job("drives = { hip = { stall_torque = 300 } }\n", "job.toml");
  EXPECT_EQ(inline_tables.design.hip.stall_torque, 300.0);
}

TEST(JobFile, ArraysOfFour) {
  Job job = parse_job("[gait]\nx2 = [0.08, 0.05, 0.07, 0.06]\ngamma = [1, -1, 1, -1]\n", "job.toml");
  EXPECT_EQ(job.design.x2, (std::array<double, 4>{0.08, 0.05, 0.07, 0.06}));
  EXPECT_EQ(job.design.gamma, (std::array<int, 4>{1, -1, 1, -1}));
  Job one = parse_job("gait.x2 = 0.05\ngait.gamma = -1\n", "job.toml");
  EXPECT_EQ(one.design.x2, (std::array<double, 4>{0.05, 0.05, 0.05, 0.05}));
  EXPECT_EQ(one.design.gamma, (std::array<int, 4>{-1, -1, -1, -1}));

  std::string e = parse_error("[gait]\nx2 = [0.08, 0.05, 0.07]\n");
  EXPECT_NE(e.find("job.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("exactly 4"), std::string::npos) << e;
  e = parse_error("[gait]\ns = 0.3\ngamma = [1, -1, 2, 1]\n");
  EXPECT_NE(e.find("job.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("gait.gamma[2]"), std::string::npos) << e;
  e = parse_error("gait.gamma = 1.0\n");
  EXPECT_NE(e.find("integer"), std::string::npos) << e;
  e = parse_error("gait.gamma = 0\n");
  EXPECT_NE(e.find("+1 or -1"), std::string::npos) << e;
  e = parse_error("gait.x2 = [0.08, \"a\", 0.07, 0.06]\n");
  EXPECT_NE(e.find("gait.x2[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
  e = parse_error("gait.x2 = \"wide\"\n");
  EXPECT_NE(e.find("gait.x2"), std::string::npos) << e;
}

TEST(JobFile, Lift) {
  EXPECT_EQ(parse_job("gait.lift = \"min\"", "j").design.lift_rule, LiftRule::HalfMinClearance);
  EXPECT_EQ(parse_job("gait.lift = \"max\"", "j").design.lift_rule, LiftRule::HalfMaxClearance);
  Job fixed = parse_job("gait.lift = 0.04", "j");
  EXPECT_EQ(fixed.design.lift_rule, LiftRule::Fixed);
  EXPECT_EQ(fixed.design.lift_value, 0.04);
  std::string e = parse_error("\ngait.lift = \"middle\"\n");
  EXPECT_NE(e.find("job.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("\"min\""), std::string::npos) << e;
  EXPECT_NE(parse_error("gait.lift = -0.01").find("must be > 0"), std::string::npos);
  EXPECT_NE(parse_error("gait.lift = true").find("expected a number"), std::string::npos);
}

TEST(JobFile, Errors) {
  struct Case {
    std::string text, must_contain1, must_contain2;
  };
  const std::vector<Case> cases = {
      {"[robot]\nl2 = \n", "job.toml:2:", "malformed TOML"},
      {"[robot]\nl2 = 0.1\nl2 = 0.2\n", "job.toml:3:", "malformed TOML"},
      {"\n[robot]\nl3 = 0.1\n", "job.toml:3:1: robot.l3: unknown key", "did you mean 'robot.l1'"},
      {"[robots]\nl2 = 0.1\n", "job.toml:1:", "unknown table"},
      {"[drives.elbow]\nmax_speed = 1\n", "drives.elbow", "unknown table"},
      {"colour = \"red\"\n", "job.toml:1:1: colour", "unknown key"},
      {"robot = 3\n", "job.toml:1:", "expected a table"},
      {"[robot]\n\nl2 = \"long\"\n", "job.toml:3:", "robot.l2: expected a number, got a string"},
      {"[robot]\nl2 = [0.1]\n", "job.toml:2:", "expected a number"},
      {"[robot]\nl2 = nan\n", "job.toml:2:", "finite"},
      {"[robot]\nl2 = inf\n", "job.toml:2:", "finite"},
      {"[robot]\nl2 = -0.15\n", "robot.l2", "must be > 0"},
      {"[robot]\nl1 = 0\n", "robot.l1", "must be > 0"},
      {"[mass]\nm = 0\n", "mass.m", "must be > 0"},
      {"[mass]\nI1 = -1\n", "mass.I1", "must be > 0"},
      {"[env]\nmu = 0\n", "env.mu", "must be > 0"},
      {"[gait]\ntau_ratio = 0.25\n", "gait.tau_ratio", "0.25"},
      {"[solver]\nsamples = 0\n", "solver.samples", "job.toml:2:"},
      {"[solver]\nsamples = 100.5\n", "solver.samples", "integer"},
      {"[solver]\nkappa = \"half\"\n", "job.toml:2:", "solver.kappa: expected one of \"quarter\", \"minmax\""},
      {"[solver]\nmode = \"fast\"\n", "job.toml:2:", "\"exact\", \"scan\""},
      {"[solver]\nmode = 1\n", "solver.mode", "expected a string"},
      {"title = 3\n", "title", "expected a string"},
      {"[output]\ntrajectories = \"some\"\n", "output.trajectories", "\"best\""},
      {"[output]\nbest = 0\n", "output.best", "integer in [1, 2^30], got 0"},
      {"[output]\nfile = 3\n", "output.file", "expected a string"},
      {"[output]\nformat = \"csv\"\n", "output.format", "unknown key"},
      {"[optimize]\nmethod = \"newton\"\nvariables = [{ key = \"robot.l2\", lower = 0.1, upper = 0.2 }]\n",
       "optimize.method", "cobyla"},
      {"[optimize]\n", "[optimize]", "variables"},
      {"[optimize]\nvariables = [{ key = \"robot.l9\", lower = 0.1, upper = 0.2 }]\n", "robot.l9", "job.toml:2:"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.2, upper = 0.1 }]\n", "lower < upper", "job.toml:2:"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.1 }]\n", "missing field 'upper'", "job.toml:2:"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.1, upper = 0.2, step = 1 }]\n", "unknown field 'step'",
       "job.toml:2:"},
      {"[optimize]\nvariables = [{ key = \"gait.x2\", lower = 0.0, upper = 0.1 }, "
       "{ key = \"gait.x2[1]\", lower = 0.0, upper = 0.1 }]\n",
       "overlaps", "gait.x2"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.1, upper = 0.2 }]\nstarts = [[0.15, 0.3]]\n",
       "job.toml:3:", "expected 1"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.1, upper = 0.2 }]\nstarts = [[0.25]]\n",
       "job.toml:3:", "outside"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.1, upper = 0.2 }]\nmax_evaluations = -5\n",
       "optimize.max_evaluations", "integer in [1, 2^30], got -5"},
      {"[optimize]\nvariables = [{ key = \"robot.l2\", lower = 0.1, upper = 0.2 }]\nxtol_rel = -1\n",
       "optimize.xtol_rel", ">= 0"},
  };
  for (const auto& c : cases) {
    std::string e = parse_error(c.text);
    EXPECT_NE(e.find(c.must_contain1), std::string::npos) << "job:\n" << c.text << "message: " << e;
    EXPECT_NE(e.find(c.must_contain2), std::string::npos) << "job:\n" << c.text << "message: " << e;
  }
}

TEST(JobFile, MissingFile) {
  std::string e = error_of([] { load_job("/nonexistent/dir/job.toml"); });
  EXPECT_EQ(e, "cannot open job file '/nonexistent/dir/job.toml': No such file or directory");
}

TEST(JobFile, LoadFromDisk) {
  auto path = std::filesystem::temp_directory_path() / ("pw_job_test_" + std::to_string(::getpid()) + ".toml");
  {
    std::ofstream f(path);
    f << "[robot]\nl2 = 0.17\n";
  }
  Job job = load_job(path.string(), {"gait.s=0.25"});
  EXPECT_EQ(job.design.l2, 0.17);
  EXPECT_EQ(job.design.s, 0.25);
  EXPECT_EQ(job.text, "[robot]\nl2 = 0.17\n");
  EXPECT_EQ(job.overrides, std::vector<std::string>{"gait.s=0.25"});
  std::filesystem::remove(path);
}

TEST(JobFile, Overrides) {
  Job job = parse_job("[robot]\nl2 = 0.2\n", "job.toml",
                      {"robot.l2=0.21", "gait.x2=[0.08,0.05,0.08,0.05]", "solver.kappa=\"minmax\"", "gait.x2[2]=0.04",
                       " gait.s = 0.26 ", "gait.lift=\"max\""});
  EXPECT_EQ(job.design.l2, 0.21);
  EXPECT_EQ(job.design.x2, (std::array<double, 4>{0.08, 0.05, 0.04, 0.05}));
  EXPECT_EQ(job.design.solver.kappa, KappaRule::MinMax);
  EXPECT_EQ(job.design.s, 0.26);
  EXPECT_EQ(job.design.lift_rule, LiftRule::HalfMaxClearance);
  // Applied in order: the last wins.
  EXPECT_EQ(parse_job("", "j", {"robot.l2=0.2", "robot.l2=0.3"}).design.l2, 0.3);
  // Study keys too.
  Job study = parse_job("", "j", {"output.file=\"x.h5\"", "sweep.axes=[{key=\"gait.s\", values=[0.1, 0.2]}]"});
  EXPECT_EQ(study.output.file, "x.h5");
  ASSERT_EQ(study.sweep.axes.size(), 1u);
  EXPECT_EQ(study.sweep.axes[0].values, (std::vector<double>{0.1, 0.2}));

  std::string e = parse_error("", {"robot.l3=0.2"});
  EXPECT_EQ(e.rfind("--set robot.l3: unknown key (", 0), 0u) << e;
  EXPECT_NE(e.find("expected one of robot.a, robot.b"), std::string::npos) << e;
  e = parse_error("", {"gait.x2[7]=0.1"});
  EXPECT_EQ(e.rfind("--set gait.x2[7]: unknown key", 0), 0u) << e;
  e = parse_error("", {"robot.l2"});
  EXPECT_NE(e.find("expected KEY=VALUE"), std::string::npos) << e;
  e = parse_error("", {"robot.l2=[0.1,"});
  EXPECT_EQ(e.rfind("--set robot.l2: malformed value", 0), 0u) << e;
  e = parse_error("", {"robot.l2=-1"});
  EXPECT_EQ(e, "--set robot.l2: must be > 0, got -1");
  e = parse_error("", {"robot.l2=abc"});
  EXPECT_EQ(e.rfind("--set robot.l2: malformed value", 0), 0u) << e;
  e = parse_error("", {"solver.mode=\"slow\""});
  EXPECT_EQ(e.rfind("--set solver.mode: expected one of", 0), 0u) << e;
  e = parse_error("", {"gait.x2=[1,2]"});
  EXPECT_NE(e.find("--set gait.x2"), std::string::npos) << e;
  EXPECT_NE(e.find("exactly 4"), std::string::npos) << e;
}

TEST(JobFile, SweepRange) {
  Job job = parse_job(
      "[sweep]\naxes = [ { key = \"gait.s\", from = 0.01, to = 0.46, step = 0.05 },\n"
      "         { key = \"gait.x2\", values = [0.14, 0.11] } ]\n",
      "job.toml");
  ASSERT_TRUE(job.sweep.present());
  ASSERT_EQ(job.sweep.axes.size(), 2u);
  const auto& s = job.sweep.axes[0];
  EXPECT_EQ(s.key, "gait.s");
  ASSERT_EQ(s.values.size(), 10u);
  EXPECT_NEAR(s.values.front(), 0.01, 1e-15);
  EXPECT_NEAR(s.values.back(), 0.46, 1e-12);
  for (std::size_t k = 0; k < s.values.size(); ++k) EXPECT_NEAR(s.values[k], 0.01 + 0.05 * double(k), 1e-12);
  EXPECT_EQ(job.sweep.axes[1].key, "gait.x2");
  EXPECT_EQ(job.sweep.axes[1].values, (std::vector<double>{0.14, 0.11}));
}

TEST(JobFile, SweepRangesRobustToRounding) {
  auto axis = [](const std::string& range) {
    Job job = parse_job("sweep.axes = [ { key = \"gait.x2[1]\", " + range + " } ]\n", "j");
    return job.sweep.axes.at(0).values;
  };
  auto v = axis("from = 0.02, to = 0.14, step = 0.03");  // Table 2's x2: 5 values
  ASSERT_EQ(v.size(), 5u);
  EXPECT_NEAR(v.back(), 0.14, 1e-12);
  v = axis("from = 0.1, to = 0.3, step = 0.1");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v.back(), 0.3, 1e-12);
  v = axis("from = 0.1, to = 0.35, step = 0.1");  // `to` not on the grid: stop below it
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v.back(), 0.3, 1e-12);
  v = axis("from = 0.3, to = 0.1, step = -0.1");  // descending
  ASSERT_EQ(v.size(), 3u);
  EXPECT_NEAR(v.back(), 0.1, 1e-12);
  v = axis("from = 0.2, to = 0.2, step = 0.1");  // one point
  EXPECT_EQ(v, std::vector<double>{0.2});
  v = axis("from = 0, to = 2, step = 1");  // integers
  EXPECT_EQ(v, (std::vector<double>{0, 1, 2}));
}

TEST(JobFile, SweepRefusals) {
  struct Case {
    std::string axes, must_contain;
  };
  const std::vector<Case> cases = {
      {"{ key = \"robot.l3\", values = [0.1] }", "unknown parameter 'robot.l3'"},
      {"{ key = \"gait.s\", from = 0.5, to = 0.1, step = 0.05 }", "empty range"},
      {"{ key = \"gait.s\", from = 0.1, to = 0.5, step = 0 }", "must not be 0"},
      {"{ key = \"gait.s\", from = 0.1, to = 0.5, step = -0.05 }", "wrong sign"},
      {"{ key = \"gait.s\", values = [0.1, \"a\"] }", "expected a number"},
      {"{ key = \"gait.s\", values = 0.1 }", "expected an array"},
      {"{ key = \"gait.s\", values = [0.1], from = 0.1, to = 0.2, step = 0.1 }", "not both"},
      {"{ key = \"gait.s\" }", "expected 'values"},
      {"{ key = \"gait.s\", from = 0.1, to = 0.2 }", "missing field 'step'"},
      {"{ key = \"gait.s\", values = [0.1] }, { key = \"gait.s\", values = [0.2] }", "overlaps axis 'gait.s'"},
      {"{ key = \"gait.x2\", values = [0.1] }, { key = \"gait.x2[1]\", values = [0.2] }", "overlaps axis 'gait.x2'"},
      {"{ key = \"gait.x2[1]\", values = [0.1] }, { key = \"gait.x2\", values = [0.2] }", "overlaps"},
      {"{ key = \"gait.s\", values = [] }", "at least one value"},
      {"{ key = \"gait.s\", values = [0.1, -0.2] }", "must be > 0"},
      {"{ key = \"gait.s\", from = -0.1, to = 0.2, step = 0.1 }", "must be > 0"},
      {"{ key = \"gait.s\", values = [nan] }", "finite"},
      {"{ key = \"gait.s\", values = [0.1], colour = 1 }", "unknown field 'colour'"},
      {"{ values = [0.1] }", "missing field 'key'"},
      {"0.1", "expected { key"},
  };
  for (const auto& c : cases) {
    std::string text = "title = \"x\"\n[sweep]\naxes = [ " + c.axes + " ]\n";
    std::string e = parse_error(text);
    EXPECT_NE(e.find("job.toml:3:"), std::string::npos) << c.axes << " -> " << e;
    EXPECT_NE(e.find(c.must_contain), std::string::npos) << c.axes << " -> " << e;
  }
  EXPECT_NE(parse_error("[sweep]\naxes = []\n").find("non-empty 'axes'"), std::string::npos);
  EXPECT_NE(parse_error("[sweep]\n").find("non-empty 'axes'"), std::string::npos);
  EXPECT_NE(parse_error("[sweep]\nthreads = 3\n").find("sweep.threads: unknown key"), std::string::npos);
}

TEST(JobFile, OutputAndOptimize) {
  Job job = parse_job(
      "[output]\nfile = \"results/x.h5\"\ntrajectories = \"best\"\nbest = 3\n"
      "[optimize]\nmethod = \"sbplx\"\n"
      "variables = [ { key = \"robot.l2\", lower = 0.13, upper = 0.25 },\n"
      "              { key = \"gait.x2\", lower = 0.0, upper = 0.14 } ]\n"
      "best = 4\nstarts = [[0.15, 0.08], [0.2, 0.1]]\nxtol_rel = 1e-5\nftol_rel = 0\nmax_evaluations = 500\n",
      "job.toml");
  EXPECT_EQ(job.output.file, "results/x.h5");
  EXPECT_EQ(job.output.trajectories, TrajectoryOutput::Best);
  EXPECT_EQ(job.output.best, 3);
  const auto& o = job.optimize;
  EXPECT_TRUE(o.present);
  EXPECT_EQ(o.method, OptimizeMethod::Sbplx);
  ASSERT_EQ(o.variables.size(), 2u);
  EXPECT_EQ(o.variables[0].key, "robot.l2");
  EXPECT_EQ(o.variables[0].lower, 0.13);
  EXPECT_EQ(o.variables[0].upper, 0.25);
  EXPECT_EQ(o.variables[1].key, "gait.x2");
  EXPECT_EQ(o.best, 4);
  EXPECT_EQ(o.starts, (std::vector<std::vector<double>>{{0.15, 0.08}, {0.2, 0.1}}));
  EXPECT_EQ(o.xtol_rel, 1e-5);
  EXPECT_EQ(o.ftol_rel, 0.0);
  EXPECT_EQ(o.max_evaluations, 500);
  Job all = parse_job("output.trajectories = \"all\"", "j");
  EXPECT_EQ(all.output.trajectories, TrajectoryOutput::All);
}

// The fingerprint is the resolved job (tests/io/output_safety_test.cpp has the details): the path, spaces
// and repeated --set of one value do not count; values do.
TEST(JobFile, Fingerprint) {
  Job a = parse_job("robot.l2 = 0.2\n", "a.toml");
  Job b = parse_job("robot.l2 = 0.2\n", "b.toml");  // the path does not count
  Job c = parse_job("robot.l2 = 0.2 \n", "a.toml");
  Job d = parse_job("robot.l2 = 0.2\n", "a.toml", {"gait.s=0.2"});
  Job e = parse_job("robot.l2 = 0.2\n", "a.toml", {"gait.s=0.2", "gait.s=0.2"});
  EXPECT_EQ(job_fingerprint(a), job_fingerprint(b));
  EXPECT_EQ(job_fingerprint(a), job_fingerprint(c));
  EXPECT_NE(job_fingerprint(a), job_fingerprint(d));
  EXPECT_EQ(job_fingerprint(d), job_fingerprint(e));
  EXPECT_NE(job_fingerprint(parse_job("", "e")), job_fingerprint(a));
}

}  // namespace
}  // namespace pw
