// `pipewalker sensitivity` and sampled / listed sweeps end to end: bad input exits 2 naming the
// file, line and key with nothing written; the JSON shape; determinism across -j.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using pw_test::run_pipewalker;

class StudyCli : public ::testing::Test {
 protected:
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("pw_study_cli_" + std::to_string(::getpid()) + "_" +
                                       ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
  std::string path(const std::string& name) const { return (dir / name).string(); }
};

#define EXPECT_HAS(haystack, needle) EXPECT_NE(std::string(haystack).find(needle), std::string::npos) << (haystack)

const char* kSmallStudy = R"([sensitivity]
method = "sobol"
n = 64
seed = 3
bootstrap = 50
parameters = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.06, upper = 0.48 },
               { key = "gait.x2", lower = -0.21, upper = 0.21 } ]
)";

TEST_F(StudyCli, BadInputExits2WithFileLineAndKey) {
  struct Case {
    std::string what, command, text, expect;
  };
  const std::vector<Case> cases = {
      {"lower >= upper", "sensitivity", "[sensitivity]\nparameters = [ { key = \"gait.s\", lower = 0.3, upper = 0.2 } ]\n",
       "bad.toml:2:"},
      {"unknown key", "sensitivity", "[sensitivity]\nparameters = [ { key = \"gait.z\", lower = 0.1, upper = 0.2 } ]\n",
       "unknown parameter 'gait.z'"},
      {"n < 2", "sensitivity", "[sensitivity]\nn = 1\nparameters = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n",
       "bad.toml:2:"},
      {"no table", "sensitivity", "[gait]\ns = 0.2\n", "no [sensitivity] table"},
      {"sampled lower >= upper", "sweep",
       "[sweep]\nsampling = { method = \"lhs\", n = 8 }\naxes = [ { key = \"gait.s\", lower = 0.2, upper = 0.1 } ]\n", "bad.toml:3:"},
      {"sampled n < 2", "sweep",
       "[sweep]\nsampling = { method = \"lhs\", n = 0 }\naxes = [ { key = \"gait.s\", lower = 0.1, upper = 0.2 } ]\n",
       "sweep.sampling.n"},
      {"csv unknown column", "sweep", "[sweep]\npoints = \"bad-col.csv\"\n", "bad-col.csv:1: column 2: unknown key 'gait.t'"},
      {"csv non-number", "sweep", "[sweep]\npoints = \"bad-num.csv\"\n", "bad-num.csv:3: gait.s: expected a finite number, got '0.1x'"},
  };
  write("bad-col.csv", "robot.l2,gait.t\n0.2,0.1\n");
  write("bad-num.csv", "robot.l2,gait.s\n0.2,0.1\n0.2,0.1x\n");
  for (const auto& c : cases) {
    const std::string job = write("bad.toml", c.text);
    const auto r = run_pipewalker(dir, c.command + " '" + job + "' -o '" + path("bad.h5") + "'");
    EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
    EXPECT_HAS(r.err, c.expect);
    EXPECT_FALSE(fs::exists(path("bad.h5"))) << c.what;
    EXPECT_FALSE(fs::exists(path("bad.h5.chunks"))) << c.what;
  }
}

TEST_F(StudyCli, SensitivityJsonShapeAndThreadIndependence) {
  const std::string job = write("study.toml", kSmallStudy);
  const auto one = run_pipewalker(dir, "sensitivity '" + job + "' --json -j 1 -q -o '" + path("a.h5") + "'");
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = run_pipewalker(dir, "sensitivity '" + job + "' --json -j 2 -q -o '" + path("b.h5") + "'");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  const auto j = nlohmann::ordered_json::parse(one.out);  // keeps the printed order
  EXPECT_EQ(j["output"], "V");
  ASSERT_EQ(j["parameters"].size(), 3u);
  for (const char* key : {"robot.l2", "gait.s", "gait.x2"})
    for (const char* field : {"S1", "S1_conf", "ST", "ST_conf"}) EXPECT_TRUE(j["parameters"][key][field].is_number()) << key << field;
  // Ranked by ST, largest first (ordered as printed).
  double last = 2;
  for (const auto& [key, v] : j["parameters"].items()) {
    EXPECT_LE(v["ST"].get<double>(), last) << key;
    last = v["ST"].get<double>();
  }
  EXPECT_EQ(j["evaluations"], 64 * 5);
  const double f = j["feasible_fraction"].get<double>();
  EXPECT_GT(f, 0.1);
  EXPECT_LT(f, 0.9);
  // The table: a header and one row per parameter, ranked by ST.
  const auto table = run_pipewalker(dir, "sensitivity '" + job + "' -q -o '" + path("c.h5") + "'");
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_HAS(table.out, "parameter");
  EXPECT_HAS(table.out, "S1 conf");
  EXPECT_HAS(table.out, "ST conf");
  EXPECT_HAS(table.out, "320 evaluations");
}

}  // namespace
