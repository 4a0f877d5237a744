// The `pipewalker` executable end to end: exit codes, messages, JSON, and simulate's HDF5 file.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/h5_read.hpp"
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace {

namespace fs = std::filesystem;

using pw_test::kExe;
using pw_test::slurp;
const std::string kExample1 = PIPEWALKER_SOURCE_DIR "/configs/paper/example1.toml";
const std::string kAsPrinted = PIPEWALKER_SOURCE_DIR "/configs/paper/as-printed.toml";

using Result = pw_test::CliResult;

class CliTest : public pw_test::ScratchTest {
 protected:
  CliTest() : ScratchTest("pw_cli_test_") {}
  // Runs `pipewalker ARGS` (ARGS already shell-quoted), capturing stdout and stderr.
  Result run(const std::string& args) const { return pw_test::run_pipewalker(dir_, args); }

  std::vector<std::string> files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

const auto& q = pw_test::shell_quote;

// Minimal JSON access: the text after "key": up to the next ',' or '}' (top-level keys only
// appear once and before nested objects in our output, so a plain search suffices).
std::string json_raw(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  auto pos = json.find(k);
  if (pos == std::string::npos) return "<missing>";
  pos += k.size();
  while (pos < json.size() && json[pos] == ' ') ++pos;
  auto end = json.find_first_of(",}", pos);
  return json.substr(pos, end - pos);
}

double json_number(const std::string& json, const std::string& key) {
  std::string raw = json_raw(json, key);
  char* end = nullptr;
  double v = std::strtod(raw.c_str(), &end);
  if (end == raw.c_str()) return std::nan("");
  return v;
}

TEST_F(CliTest, VersionAndHelp) {
  Result v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("pipewalker 0."), std::string::npos) << v.out;
  Result h = run("--help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("speed"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("simulate"), std::string::npos) << h.out;
  Result hs = run("speed --help");
  EXPECT_EQ(hs.code, 0);
  EXPECT_NE(hs.out.find("--json"), std::string::npos) << hs.out;
  EXPECT_NE(hs.out.find("--set"), std::string::npos) << hs.out;
  Result hm = run("simulate --help");
  EXPECT_EQ(hm.code, 0);
  EXPECT_NE(hm.out.find("--speed"), std::string::npos) << hm.out;
  EXPECT_NE(hm.out.find("--force"), std::string::npos) << hm.out;
  EXPECT_EQ(run("").code, 2);  // a subcommand is required
  EXPECT_EQ(run("fly").code, 2);
}

TEST_F(CliTest, SpeedOfExample1) {
  Result r = run("speed " + q(kExample1) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json_number(r.out, "V"), 0.079, 1e-12) << r.out;  // the paper's Example 1
  EXPECT_EQ(json_raw(r.out, "feasible"), "true") << r.out;
  EXPECT_EQ(json_raw(r.out, "status"), "\"feasible\"") << r.out;
  EXPECT_EQ(json_raw(r.out, "condition"), "null") << r.out;
  EXPECT_EQ(json_raw(r.out, "mode"), "\"exact\"") << r.out;
  EXPECT_EQ(json_raw(r.out, "kappa"), "\"quarter\"") << r.out;
  const double ve = json_number(r.out, "V_exact");
  EXPECT_GE(ve, 0.079);
  EXPECT_LT(ve, 0.080);
  EXPECT_GE(json_number(r.out, "seconds"), 0.0);
  // Shortest round-trip numbers (0.079, not 0.079000000000000001); legs 1-based; margins named,
  // with units.
  EXPECT_NE(r.out.find("\"V\":0.079,"), std::string::npos) << r.out;
  const nlohmann::json js = nlohmann::json::parse(r.out);
  EXPECT_EQ(js["V"].get<double>(), 0.079);
  EXPECT_EQ(js["units"]["V"], "m/s");
  EXPECT_EQ(js["binding"]["leg"], 1) << r.out;
  EXPECT_EQ(js["binding"]["joint"], "hip") << r.out;
  for (const char* kind : {"speed", "torque"}) {
    const auto& m = js["margins"][kind];
    EXPECT_EQ(m["units"], std::string(kind) == "speed" ? "rad/s" : "N m") << kind;
    ASSERT_EQ(m["legs"].size(), 8u) << kind;
    for (int leg = 0; leg < 8; ++leg) {
      EXPECT_EQ(m["legs"][std::size_t(leg)]["leg"], leg + 1);
      EXPECT_GE(m["legs"][std::size_t(leg)]["hip"].get<double>(), -1e-9);
      EXPECT_GE(m["legs"][std::size_t(leg)]["knee"].get<double>(), -1e-9);
    }
  }
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one JSON object on one line";

  Result h = run("speed " + q(kExample1));
  ASSERT_EQ(h.code, 0) << h.err;
  EXPECT_NE(h.out.find("V "), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("feasible"), std::string::npos) << h.out;
  EXPECT_NE(h.out.find("binding"), std::string::npos) << h.out;

  // Overrides reach the design: scan mode gives the same V and no V_exact.
  Result s = run("speed " + q(kExample1) + " --json --set 'solver.mode=\"scan\"'");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NEAR(json_number(s.out, "V"), 0.079, 1e-12) << s.out;
  EXPECT_EQ(json_raw(s.out, "V_exact"), "null") << s.out;
  EXPECT_EQ(json_raw(s.out, "mode"), "\"scan\"") << s.out;
}

TEST_F(CliTest, SpeedAsPrinted) {
  // docs/MODEL.md#knee-speed-limit: with the printed knee w0 = 0.682 rad/s Example 1 gives 0.034 m/s.
  Result r = run("speed " + q(kAsPrinted) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(json_number(r.out, "V"), 0.034, 1e-12) << r.out;
}

TEST_F(CliTest, UnreachableDesignIsAnAnswer) {
  // l1 + l2 = 0.2 < h = 0.2625: the feet cannot reach the wall.
  Result r = run("speed " + q(kExample1) + " --json --set robot.l2=0.05");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json_raw(r.out, "feasible"), "false") << r.out;
  EXPECT_EQ(json_raw(r.out, "V"), "null") << r.out;
  EXPECT_EQ(json_raw(r.out, "V_exact"), "null") << r.out;
  EXPECT_EQ(json_raw(r.out, "status"), "\"infeasible\"") << r.out;
  EXPECT_NE(json_raw(r.out, "condition"), "null") << r.out;
  EXPECT_EQ(json_raw(r.out, "binding"), "null") << r.out;
  Result h = run("speed " + q(kExample1) + " --set robot.l2=0.05");
  EXPECT_EQ(h.code, 0) << h.err;
  EXPECT_NE(h.out.find("infeasible"), std::string::npos) << h.out;
}

TEST_F(CliTest, BadInputExitsWith2AndNamesTheProblem) {
  struct Case {
    std::string job_text;  // empty: use example1.toml
    std::string args;      // after "speed JOB"
    std::string must_contain;
  };
  const std::vector<Case> cases = {
      {"[robot]\nl2 = \n", "", ":2:"},
      {"[robot]\nl3 = 0.1\n", "", "robot.l3"},
      {"[robot]\nl2 = \"x\"\n", "", "robot.l2"},
      {"[robot]\nl2 = nan\n", "", "robot.l2"},
      {"[robot]\nl2 = inf\n", "", "robot.l2"},
      {"[robot]\nl2 = -0.1\n", "", "robot.l2"},
      {"[mass]\nm = 0\n", "", "mass.m"},
      {"[mass]\nI1 = 0\n", "", "mass.I1"},
      {"[env]\nmu = -1\n", "", "env.mu"},
      {"[solver]\nkappa = \"half\"\n", "", "solver.kappa"},
      {"[solver]\nmode = \"fast\"\n", "", "solver.mode"},
      {"[gait]\nlift = \"high\"\n", "", "gait.lift"},
      {"[gait]\ngamma = 2\n", "", "gait.gamma"},
      {"[gait]\nx2 = [0.1, 0.1]\n", "", "gait.x2"},
      {"[sweep]\naxes = [{ key = \"gait.s\", from = 0.5, to = 0.1, step = 0.1 }]\n", "", "gait.s"},
      {"", "--set robot.l3=0.2", "--set robot.l3: unknown key"},
      {"", "--set robot.l2=-1", "--set robot.l2"},
      {"", "--set robot.l2", "--set robot.l2"},
      {"", "--set 'gait.x2=[0.1,'", "--set gait.x2"},
      {"", "--set 'solver.kappa=\"half\"'", "--set solver.kappa"},
  };
  for (const auto& c : cases) {
    const std::string job = c.job_text.empty() ? kExample1 : write("bad.toml", c.job_text);
    Result r = run("speed " + q(job) + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.job_text << c.args << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.must_contain), std::string::npos) << c.job_text << c.args << "\n" << r.err;
    if (!c.job_text.empty()) {
      EXPECT_NE(r.err.find("bad.toml"), std::string::npos) << r.err;
    }
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  Result missing = run("speed " + q((dir_ / "nope.toml").string()));
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("cannot open job file '" + (dir_ / "nope.toml").string() + "': No such file or directory"),
            std::string::npos)
      << missing.err;
  EXPECT_EQ(run("speed").code, 2);  // the job is required
  EXPECT_EQ(run("speed " + q(kExample1) + " --jsn").code, 2);
}

// At exactly V_exact the binding limit holds with equality: `simulate` there warns of nothing
// (legs 5-8 read the law half a period later and may round the slack to -1e-15), while a speed
// 1e-7 above it breaks the limit and says so. The design is question 1's answer, vertical pipe.
TEST_F(CliTest, SimulateAtVExactBreaksNothingAndJustAboveItDoes) {
  const std::string job = (dir_ / "vexact.toml").string();
  {
    std::ofstream f(job);
    f << "[robot]\nl2 = 0.25\n[gait]\ns = 0.14375067111515955\nx2 = 0.1485603551648617\n"
         "[pipe]\ninclination = 1.5707963267948966\n";
  }
  Result sp = run("speed " + q(job) + " --json");
  ASSERT_EQ(sp.code, 0) << sp.err;
  const std::string v_exact = json_raw(sp.out, "V_exact");  // shortest round-trip text of the double
  Result at = run("simulate " + q(job) + " --speed " + v_exact + " -o " + q((dir_ / "at.h5").string()));
  ASSERT_EQ(at.code, 0) << at.err;
  EXPECT_EQ(at.err.find("broken"), std::string::npos) << at.err;
  char above[64];
  std::snprintf(above, sizeof above, "%.17g", std::strtod(v_exact.c_str(), nullptr) * (1.0 + 1e-7));
  Result over = run("simulate " + q(job) + " --speed " + above + " -o " + q((dir_ / "over.h5").string()));
  ASSERT_EQ(over.code, 0) << over.err;
  EXPECT_NE(over.err.find("drive limits broken"), std::string::npos) << over.err;
}

TEST_F(CliTest, SimulateWritesTheStepFile) {
  const std::string out = (dir_ / "step.h5").string();
  Result r = run("simulate " + q(kExample1) + " --speed 0.05 -o " + q(out));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  ASSERT_TRUE(fs::exists(out));
  {
    pw::h5::Handle f = pw::h5::open_file(out);
    auto shape = [&](const char* name) { return pw_test::dims_of(f, name); };
    auto units = [&](const char* name) { return pw_test::dataset_attr(f, name, "units"); };
    EXPECT_EQ(shape("sample"), std::vector<hsize_t>{101});
    EXPECT_EQ(shape("leg"), std::vector<hsize_t>{8});
    EXPECT_EQ(shape("t"), std::vector<hsize_t>{101});
    EXPECT_EQ(shape("q"), (std::vector<hsize_t>{101, 8, 2}));
    EXPECT_EQ(shape("torque"), (std::vector<hsize_t>{101, 8, 2}));
    EXPECT_EQ(shape("foot"), (std::vector<hsize_t>{101, 8, 2}));
    EXPECT_EQ(shape("reaction"), (std::vector<hsize_t>{101, 8, 3}));
    EXPECT_EQ(shape("supporting"), (std::vector<hsize_t>{101, 8}));
    EXPECT_EQ(units("t"), "s");
    EXPECT_EQ(units("q"), "rad");
    EXPECT_EQ(units("qdot"), "rad/s");
    EXPECT_EQ(units("qddot"), "rad/s^2");
    EXPECT_EQ(units("torque"), "N m");
    EXPECT_EQ(units("reaction"), "N");
    EXPECT_EQ(pw_test::attr_string(f, "kind"), "step");
    EXPECT_EQ(pw_test::attr_double(f, "speed"), 0.05);
  }

  // No overwrite without --force; the file is left as it was, no partial file.
  const auto before = fs::last_write_time(out);
  Result again = run("simulate " + q(kExample1) + " --speed 0.06 -o " + q(out));
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("output '" + out + "' exists; use --force to overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(fs::last_write_time(out), before);
  Result forced = run("simulate " + q(kExample1) + " --speed 0.06 -o " + q(out) + " --force");
  EXPECT_EQ(forced.code, 0) << forced.err;
  {
    pw::h5::Handle f = pw::h5::open_file(out);
    EXPECT_EQ(pw_test::attr_double(f, "speed"), 0.06);
  }
  EXPECT_EQ(files(), std::vector<std::string>{"step.h5"});
}

TEST_F(CliTest, SimulateRefusals) {
  const std::string out = (dir_ / "s.h5").string();
  for (const std::string speed : {"0", "-0.1", "nan", "inf"}) {
    Result r = run("simulate " + q(kExample1) + " --speed " + speed + " -o " + q(out));
    EXPECT_EQ(r.code, 2) << speed << ": " << r.err;
    EXPECT_NE(r.err.find("--speed"), std::string::npos) << r.err;
  }
  EXPECT_EQ(run("simulate " + q(kExample1) + " -o " + q(out)).code, 2);        // --speed required
  EXPECT_EQ(run("simulate " + q(kExample1) + " --speed 0.05").code, 2);         // -o required
  EXPECT_EQ(run("simulate " + q(kExample1) + " --speed fast -o " + q(out)).code, 2);
  // Unreachable: the kinematics fail, nothing is written.
  Result u = run("simulate " + q(kExample1) + " --speed 0.05 -o " + q(out) + " --set robot.l2=0.05");
  EXPECT_EQ(u.code, 2) << u.err;
  EXPECT_NE(u.err.find("(1.6)"), std::string::npos) << u.err;
  Result bad = run("simulate " + q(write("bad.toml", "robot.l2 = 0\n")) + " --speed 0.05 -o " + q(out));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.toml"), std::string::npos) << bad.err;
  EXPECT_EQ(files(), std::vector<std::string>{"bad.toml"});  // no output, no partial file
}

TEST_F(CliTest, SimulateAnInfeasibleGaitWarns) {
  // x2 beyond (5.7) (0.1301 m for Example 1) but within reach: simulated, with a warning.
  const std::string out = (dir_ / "w.h5").string();
  Result r = run("simulate " + q(kExample1) + " --speed 0.05 -o " + q(out) + " --set gait.x2=0.132");
  ASSERT_EQ(r.code, 0) << r.err;  // within reach: 0.132 m < the kinematic limit of Example 1
  EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
