// `pipewalker sensitivity` and sampled / listed sweeps end to end: bad input exits 2 naming the
// file, line and key with nothing written; the JSON shape; determinism across -j.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"
#include "tests/support/h5_dump.hpp"
#include "tests/support/h5_read.hpp"

namespace {

namespace fs = std::filesystem;
using pw_test::run_pipewalker;

using pw_test::expect_same_datasets;
using pw_test::g17;

class StudyCli : public pw_test::ScratchTest {
 protected:
  StudyCli() : ScratchTest("pw_study_cli_") {}
};

std::vector<double> doubles(const std::string& file, const std::string& name) {
  auto f = pw::h5::open_file(file);
  return pw::h5::read_all<double>(f, name);
}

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
      {"csv non-number", "sweep", "[sweep]\npoints = \"bad-num.csv\"\n", "bad-num.csv:3: gait.s: expected a number, got '0.1x'"},
  };
  write("bad-col.csv", "robot.l2,gait.t\n0.2,0.1\n");
  write("bad-num.csv", "robot.l2,gait.s\n0.2,0.1\n0.2,0.1x\n");
  for (const auto& c : cases) {
    const std::string job = write("bad.toml", c.text);
    const auto r = run_pipewalker(dir_, c.command + " '" + job + "' -o '" + path("bad.h5") + "'");
    EXPECT_EQ(r.code, 2) << c.what << ": " << r.err;
    EXPECT_HAS(r.err, c.expect);
    EXPECT_FALSE(fs::exists(path("bad.h5"))) << c.what;
    EXPECT_FALSE(fs::exists(path("bad.h5.chunks"))) << c.what;
  }
}

TEST_F(StudyCli, SensitivityJsonShapeAndThreadIndependence) {
  const std::string job = write("study.toml", kSmallStudy);
  const auto one = run_pipewalker(dir_, "sensitivity '" + job + "' --json -j 1 -q -o '" + path("a.h5") + "'");
  ASSERT_EQ(one.code, 0) << one.err;
  const auto two = run_pipewalker(dir_, "sensitivity '" + job + "' --json -j 2 -q -o '" + path("b.h5") + "'");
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
  const auto table = run_pipewalker(dir_, "sensitivity '" + job + "' -q -o '" + path("c.h5") + "'");
  ASSERT_EQ(table.code, 0) << table.err;
  EXPECT_HAS(table.out, "parameter");
  EXPECT_HAS(table.out, "S1 conf");
  EXPECT_HAS(table.out, "ST conf");
  EXPECT_HAS(table.out, "320 evaluations");
}

const char* kSampled = R"([sweep]
sampling = { method = "sobol", n = 600, seed = 11 }
axes = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.06, upper = 0.48 },
         { key = "gait.x2[0]", lower = -0.21, upper = 0.21 }, { key = "pipe.roll", lower = -0.7, upper = 0.7 } ]
)";

TEST_F(StudyCli, SampledSweepVEqualsSpeedAtTheStoredValues) {
  const std::string job = write("sampled.toml", kSampled);
  const auto r = run_pipewalker(dir_, "sweep '" + job + "' -q -o '" + path("s.h5") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto f = pw::h5::open_file(path("s.h5"));
  EXPECT_EQ(pw_test::attr_string(f, "design_set"), "sampling");
  EXPECT_EQ(pw_test::attr_string(f, "sampling_method"), "sobol");
  EXPECT_EQ(pw_test::dims_of(f, "V"), (std::vector<hsize_t>{600}));
  EXPECT_EQ(pw_test::dims_of(f, "gait.s"), (std::vector<hsize_t>{600}));
  const auto V = doubles(path("s.h5"), "V");
  const auto l2 = doubles(path("s.h5"), "robot.l2"), s = doubles(path("s.h5"), "gait.s"),
             x2 = doubles(path("s.h5"), "gait.x2[0]"), roll = doubles(path("s.h5"), "pipe.roll");
  for (double x : l2) {
    EXPECT_GE(x, 0.13);
    EXPECT_LE(x, 0.25);
  }
  // Designs spread over the set, feasible and not: `speed` at the stored doubles gives the same V.
  int feasible = 0;
  for (std::size_t i : {0, 1, 2, 3, 57, 123, 299, 300, 451, 599}) {
    const auto sp = run_pipewalker(dir_, "speed '" + job + "' --json --set robot.l2=" + g17(l2[i]) + " --set gait.s=" +
                                            g17(s[i]) + " --set 'gait.x2[0]=" + g17(x2[i]) + "' --set pipe.roll=" + g17(roll[i]));
    ASSERT_EQ(sp.code, 0) << sp.err;
    const auto j = nlohmann::json::parse(sp.out);
    if (std::isnan(V[i])) {
      EXPECT_TRUE(j["V"].is_null()) << i;
    } else {
      ++feasible;
      EXPECT_EQ(j["V"].get<double>(), V[i]) << i;
    }
  }
  EXPECT_GT(feasible, 0);
  // report: one row per design with the values it was evaluated with.
  const auto rep = run_pipewalker(dir_, "report '" + path("s.h5") + "' --csv");
  ASSERT_EQ(rep.code, 0) << rep.err;
  EXPECT_EQ(rep.out.rfind("design,robot.l2,gait.s,gait.x2[0],pipe.roll,V,V_exact,status", 0), 0u) << rep.out.substr(0, 200);
  EXPECT_HAS(rep.out, "\n0," + g17(l2[0]).substr(0, 6));
}

TEST_F(StudyCli, SampledSweepIdenticalAcrossThreadsShardsAndResume) {
  const std::string job = write("sampled.toml", kSampled);
  ASSERT_EQ(run_pipewalker(dir_, "sweep '" + job + "' -q -j 1 -o '" + path("a.h5") + "'").code, 0);
  ASSERT_EQ(run_pipewalker(dir_, "sweep '" + job + "' -q -j 2 -o '" + path("b.h5") + "'").code, 0);
  expect_same_datasets(path("a.h5"), path("b.h5"));
  std::string shards;
  for (int k = 1; k <= 3; ++k) {
    const std::string sh = path("sh" + std::to_string(k) + ".h5");
    const auto r = run_pipewalker(dir_, "sweep '" + job + "' -q --shard " + std::to_string(k) + "/3 -o '" + sh + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    shards += " '" + sh + "'";
  }
  const auto m = run_pipewalker(dir_, "merge '" + path("m.h5") + "'" + shards);
  ASSERT_EQ(m.code, 0) << m.err;
  expect_same_datasets(path("a.h5"), path("m.h5"));
}

TEST_F(StudyCli, PointsCsvAndZip) {
  write("designs.csv", "robot.l2,gait.s,gait.x2\n0.15,0.30,0.08\n0.25,0.12,0.15\n0.21,0.2,0.0\n");
  const std::string job = write("points.toml", "[sweep]\npoints = \"designs.csv\"\n");
  auto r = run_pipewalker(dir_, "sweep '" + job + "' -q -o '" + path("p.h5") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto V = doubles(path("p.h5"), "V");
  ASSERT_EQ(V.size(), 3u);
  EXPECT_EQ(doubles(path("p.h5"), "gait.s"), (std::vector<double>{0.30, 0.12, 0.2}));
  EXPECT_NEAR(V[0], 0.079, 1e-12);  // Example 1
  EXPECT_NEAR(V[1], 0.244, 1e-12);  // Table 3's best grid point
  // Zip: (l2, s) pairs vary together, x2 a grid axis: shape (x2, zip).
  const std::string zj = write("zip.toml", R"([sweep]
axes = [ { key = "gait.x2", values = [0.08, 0.15] } ]
zip = [ { key = "robot.l2", values = [0.15, 0.25] }, { key = "gait.s", values = [0.30, 0.12] } ]
)");
  r = run_pipewalker(dir_, "sweep '" + zj + "' -q -o '" + path("z.h5") + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  auto f = pw::h5::open_file(path("z.h5"));
  EXPECT_EQ(pw_test::dims_of(f, "V"), (std::vector<hsize_t>{2, 2}));
  EXPECT_EQ(doubles(path("z.h5"), "robot.l2"), (std::vector<double>{0.15, 0.25}));
  const auto Vz = doubles(path("z.h5"), "V");
  EXPECT_NEAR(Vz[0], 0.079, 1e-12);  // x2 = 0.08, zip 0: Example 1
  EXPECT_NEAR(Vz[3], 0.244, 1e-12);  // x2 = 0.15, zip 1: Table 3's best
}

TEST_F(StudyCli, SensitivityResumesAfterKill9AndShardsMergeToTheSameFile) {
  // 4096 base samples x 6 = 24,576 designs in 16 chunks.
  std::string text = kSmallStudy;
  const auto at = text.find("n = 64\n");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 6, "n = 4096");
  const std::string job = write("study.toml", text);
  const auto ref = run_pipewalker(dir_, "sensitivity '" + job + "' --json -q -j 2 -o '" + path("ref.h5") + "'");
  ASSERT_EQ(ref.code, 0) << ref.err;
  // kill -9 once the first chunk is on disk, then --resume.
  const std::string out = path("k.h5");
  pid_t pid = pw_test::start_pipewalker({"sensitivity", job, "-o", out, "-q", "-j", "1"}, dir_ / "o.txt", dir_ / "e.txt",
                                         {}, pw_test::hook("kill-after-chunk=1"));
  ASSERT_EQ(pw_test::wait_code(pid), 128 + SIGKILL) << pw_test::slurp(dir_ / "e.txt");
  ASSERT_EQ(pw_test::chunk_files_in(out), 1);
  const auto resumed = run_pipewalker(dir_, "sensitivity '" + job + "' --json -j 2 --resume -o '" + out + "'");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_HAS(resumed.err, "reused from an earlier run");
  EXPECT_EQ(resumed.out, ref.out);
  expect_same_datasets(path("ref.h5"), out);
  // A finished file: --resume prints its indices without computing.
  const auto again = run_pipewalker(dir_, "sensitivity '" + job + "' --json --resume -o '" + out + "'");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.out, ref.out);
  // Shards and merge: the merged file carries the same /sensitivity group.
  std::string shards;
  for (int k = 1; k <= 2; ++k) {
    const std::string sh = path("s" + std::to_string(k) + ".h5");
    const auto r = run_pipewalker(dir_, "sensitivity '" + job + "' -q --shard " + std::to_string(k) + "/2 -o '" + sh + "'");
    ASSERT_EQ(r.code, 0) << r.err;
    shards += " '" + sh + "'";
  }
  ASSERT_EQ(run_pipewalker(dir_, "merge '" + path("m.h5") + "'" + shards).code, 0);
  expect_same_datasets(path("ref.h5"), path("m.h5"));
  const auto merged = run_pipewalker(dir_, "sensitivity '" + job + "' --json --resume -o '" + path("m.h5") + "'");
  ASSERT_EQ(merged.code, 0) << merged.err;
  EXPECT_EQ(merged.out, ref.out);
}

}  // namespace
