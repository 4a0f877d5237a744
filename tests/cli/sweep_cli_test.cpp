// `pipewalker sweep`, `merge` and `report` end to end: determinism across thread counts,
// SIGKILL/SIGINT and --resume, refusals (exit 2, nothing written), shards and merge, report.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <hdf5.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "io/hdf5.hpp"

#include "tests/support/cli_support.hpp"
#include "core/model.hpp"
#include "core/parameters.hpp"
#include "tests/support/h5_dump.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using pw_test::datasets;
using pw_test::expect_same_datasets;
using pw_test::root_attributes;
using pw_test::slurp;
using pw_test::start_pipewalker;
using pw_test::wait_code;
using Result = pw_test::CliResult;

const std::string kPaper = PIPEWALKER_SOURCE_DIR "/configs/paper";
const std::string kData = PIPEWALKER_TEST_DATA;

// ---- fixture ---------------------------------------------------------------------------------

class SweepCli : public pw_test::ScratchTest {
 protected:
  SweepCli() : ScratchTest("pw_sweep_test_", true) {}
  Result run(const std::vector<std::string>& args, const fs::path& cwd = {}) const {
    return pw_test::run_argv(dir_, args, cwd);
  }
};

// 5 x 20 x 41 = 4100 cheap designs (9 chunks of 512).
const std::string kGrid = R"(
[gait]
tau_ratio = 0.05   # 20 samples resolve the safety interval (solver.samples >= 1 / tau1)
[solver]
samples = 20
[sweep]
axes = [
  { key = "robot.l2", values = [0.13, 0.16, 0.19, 0.22, 0.25] },
  { key = "gait.s", from = 0.02, to = 0.40, step = 0.02 },
  { key = "gait.x2", from = -0.20, to = 0.20, step = 0.01 },
]
)";

TEST_F(SweepCli, OneAndTwoThreadsWriteIdenticalDatasets) {
  const std::string j = write("grid.toml", kGrid + "[output]\ntrajectories = \"all\"\n");
  Result r1 = run({"sweep", j, "-o", path("j1.h5"), "-j", "1", "--quiet"});
  ASSERT_EQ(r1.code, 0) << r1.err;
  Result r2 = run({"sweep", j, "-o", path("j2.h5"), "-j", "2"});
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_NE(r2.err.find("designs/s, 2 threads); writing"), std::string::npos) << r2.err;
  EXPECT_TRUE(r1.err.empty()) << r1.err;  // --quiet
  EXPECT_FALSE(fs::exists(path("j1.h5.chunks")));
  expect_same_datasets(path("j1.h5"), path("j2.h5"));
  const auto d = datasets(path("j1.h5"));
  EXPECT_TRUE(d.count("/trajectories/q") || d.count("trajectories/q"));
}

// The output's `title`: the job file's, a --set title=... over it, else one made from the study.
TEST_F(SweepCli, TheTitleIsTheJobsOrTheSetOne) {
  const std::string axes = "[sweep]\naxes = [ { key = \"gait.s\", values = [0.2, 0.3] } ]\n";
  const std::string titled = write("titled.toml", "title = \"pipe 2, \\\"dry\\\"\"\n" + axes), plain = write("plain.toml", axes);
  ASSERT_EQ(run({"sweep", titled, "-o", path("t1.h5"), "-q"}).code, 0);
  ASSERT_EQ(run({"sweep", titled, "-o", path("t2.h5"), "-q", "--set", "title = 'set here'"}).code, 0);
  ASSERT_EQ(run({"sweep", plain, "-o", path("t3.h5"), "-q"}).code, 0);
  EXPECT_EQ(root_attributes(path("t1.h5"))["title"], "pipe 2, \"dry\"");
  EXPECT_EQ(root_attributes(path("t2.h5"))["title"], "set here");
  const std::string made = root_attributes(path("t3.h5"))["title"];
  EXPECT_FALSE(made.empty());
  EXPECT_EQ(made.find("set here"), std::string::npos);
}

// A whole run puts each chunk into its output as soon as it is computed (from memory) and the
// chunks of an earlier run from their files, in chunk order: any mix of the two makes the
// uninterrupted file, on one thread (chunks written between computing them) or two (a writer
// thread alongside); a stopped run leaves no partial output.
TEST_F(SweepCli, ChunksComputedNowAndChunksOfAnEarlierRunMakeTheSameFile) {
  for (const std::string traj : {"none", "best"}) {
    const std::string j = write("g-" + traj + ".toml", kGrid + "[output]\ntrajectories = \"" + traj + "\"\nbest = 7\n");
    const std::string ref = path("ref-" + traj + ".h5");
    Result r = run({"sweep", j, "-o", ref, "-j", "1", "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    for (const std::string threads : {"1", "2"}) {
      SCOPED_TRACE(traj + ", -j " + threads);
      const std::string out = path("o-" + traj + threads + ".h5");
      // chunks 0 and 1 computed, then stopped; with chunk 0's file gone the resumed run computes
      // 0, 2, 3, ... and takes 1 from its file in between
      Result a = pw_test::run_argv(dir_, {"sweep", j, "-o", out, "-j", threads, "-q"}, {},
                                   pw_test::hook("stop-after-chunk=2"));
      ASSERT_EQ(a.code, 130) << a.err;
      EXPECT_FALSE(fs::exists(out));
      for (const auto& e : fs::directory_iterator(dir_))
        EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << e.path();
      ASSERT_TRUE(fs::exists(out + ".chunks/chunk-00000001.h5"));
      ASSERT_TRUE(fs::remove(out + ".chunks/chunk-00000000.h5"));
      Result b = run({"sweep", j, "-o", out, "-j", threads, "-q", "--resume"});
      ASSERT_EQ(b.code, 0) << b.err;
      expect_same_datasets(ref, out);
      EXPECT_FALSE(fs::exists(out + ".chunks"));
    }
  }
}

TEST_F(SweepCli, DefaultOutputIsUnderResultsOfTheCurrentDirectory) {
  const std::string j = write("jobs/mine.toml", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1, 0.2] } ]\n");
  Result r = run({"sweep", j, "-q"}, dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "results" / "mine.h5"));
  // [output] file is used, -o wins over it.
  const std::string k = write("jobs/named.toml", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1] } ]\n"
                                               "[output]\nfile = \"elsewhere/named-out.h5\"\n");
  ASSERT_EQ(run({"sweep", k, "-q"}, dir_).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "elsewhere" / "named-out.h5"));
  ASSERT_EQ(run({"sweep", k, "-q", "-o", path("o.h5")}, dir_).code, 0);
  EXPECT_TRUE(fs::exists(path("o.h5")));
  // A shard's default name.
  ASSERT_EQ(run({"sweep", j, "-q", "--shard", "2/3"}, dir_).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "results" / "mine.shard-2-of-3.h5"));
}

TEST_F(SweepCli, ExistingOutputIsRefusedWithoutForce) {
  const std::string j = write("t.toml", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1, 0.2] } ]\n");
  ASSERT_EQ(run({"sweep", j, "-o", path("o.h5"), "-q"}).code, 0);
  const std::string before = slurp(path("o.h5"));
  Result r = run({"sweep", j, "-o", path("o.h5")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("exists; use --force to overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(path("o.h5")), before);
  EXPECT_FALSE(fs::exists(path("o.h5.chunks")));
  EXPECT_EQ(run({"sweep", j, "-o", path("o.h5"), "-q", "--force"}).code, 0);
}

TEST_F(SweepCli, BadJobsAreRefusedBeforeAnyWork) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"unknown key", "[sweep]\naxes = [ { key = \"robot.l3\", values = [0.1] } ]\n"},
      {"empty range", "[sweep]\naxes = [ { key = \"gait.s\", from = 0.3, to = 0.1, step = 0.05 } ]\n"},
      {"empty values", "[sweep]\naxes = [ { key = \"gait.s\", values = [] } ]\n"},
      {"zero step", "[sweep]\naxes = [ { key = \"gait.s\", from = 0.1, to = 0.3, step = 0 } ]\n"},
      {"wrong-sign step", "[sweep]\naxes = [ { key = \"gait.s\", from = 0.1, to = 0.3, step = -0.05 } ]\n"},
      {"non-numeric", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1, \"x\"] } ]\n"},
      {"same key twice", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1] }, { key = \"gait.s\", values = [0.2] } ]\n"},
      {"array and element", "[sweep]\naxes = [ { key = \"gait.x2\", values = [0.1] }, { key = \"gait.x2[1]\", values = [0.2] } ]\n"},
      {"value not allowed", "[sweep]\naxes = [ { key = \"robot.l2\", values = [0.15, -0.1] } ]\n"},
      {"unknown output mode", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1] } ]\n[output]\ntrajectories = \"some\"\n"},
      {"no sweep", "[gait]\ns = 0.2\n"},
  };
  for (const auto& [what, text] : cases) {
    const std::string j = write("bad.toml", text);
    Result r = run({"sweep", j, "-o", path("bad.h5")});
    EXPECT_EQ(r.code, 2) << what << ": " << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << what << ": " << r.err;
    EXPECT_FALSE(fs::exists(path("bad.h5"))) << what;
    EXPECT_FALSE(fs::exists(path("bad.h5.chunks"))) << what;
  }
  // Bad options too.
  const std::string ok = write("ok.toml", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.1] } ]\n");
  for (std::vector<std::string> args : {std::vector<std::string>{"--shard", "5/4"}, {"--shard", "x"}, {"-j", "0"}}) {
    std::vector<std::string> a{"sweep", ok, "-o", path("bad.h5")};
    a.insert(a.end(), args.begin(), args.end());
    EXPECT_EQ(run(a).code, 2) << args[0] << " " << args[1];
    EXPECT_FALSE(fs::exists(path("bad.h5")));
    EXPECT_FALSE(fs::exists(path("bad.h5.chunks")));
  }
}

// ---- report ------------------------------------------------------------------------------

std::vector<std::vector<std::string>> read_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> r;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) r.push_back(cell);
    if (!line.empty() && line.back() == ',') r.push_back("");
    rows.push_back(r);
  }
  return rows;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  std::string s;
  while (in >> s) w.push_back(s);
  return w;
}

TEST_F(SweepCli, ReportPrintsTable2InThePapersLayout) {
  ASSERT_EQ(run({"sweep", kPaper + "/table2.toml", "-o", path("t2.h5"), "-q"}).code, 0);
  Result r = run({"report", path("t2.h5")});
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> lines;
  {
    std::istringstream in(r.out);
    std::string l;
    while (std::getline(in, l)) lines.push_back(l);
  }
  ASSERT_EQ(lines.size(), 11u) << r.out;
  const auto head = words(lines[0]);
  ASSERT_EQ(head.size(), 13u) << lines[0];  // "gait.s \ gait.x2" then 10 x2 values
  EXPECT_EQ(head[0], "gait.s");
  EXPECT_EQ(head[2], "gait.x2");
  EXPECT_EQ(head[3], "0.14");
  EXPECT_EQ(head[12], "-0.13");
  // Every cell against the paper's Table 2 (V with 3 decimals, '-' infeasible).
  const auto paper = read_csv(slurp(kData + "/table2.csv"));
  ASSERT_EQ(paper.size(), 101u);
  for (std::size_t k = 1; k < paper.size(); ++k) {
    const std::size_t i = (k - 1) / 10, j = (k - 1) % 10;
    const auto row = words(lines[1 + i]);
    ASSERT_EQ(row.size(), 11u) << lines[1 + i];
    EXPECT_DOUBLE_EQ(std::stod(row[0]), std::stod(paper[k][0]));
    EXPECT_DOUBLE_EQ(std::stod(head[3 + j]), std::stod(paper[k][1]));
    const std::string want = paper[k].size() > 2 && !paper[k][2].empty() ? paper[k][2] : "-";
    EXPECT_EQ(row[1 + j], want) << "s = " << paper[k][0] << ", x2 = " << paper[k][1];
  }
  // --csv: the long form of tests/data/table2.csv.
  Result c = run({"report", path("t2.h5"), "--csv"});
  ASSERT_EQ(c.code, 0);
  const auto rows = read_csv(c.out);
  ASSERT_EQ(rows.size(), 101u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"gait.s", "gait.x2", "V", "V_exact", "status", "binding_leg",
                                               "binding_joint", "binding_condition", "binding_phase"}));
  for (std::size_t k = 1; k < rows.size(); ++k) {
    EXPECT_DOUBLE_EQ(std::stod(rows[k][0]), std::stod(paper[k][0]));
    const bool feasible = paper[k].size() > 2 && !paper[k][2].empty();
    ASSERT_EQ(rows[k].size() > 2 && !rows[k][2].empty(), feasible) << k;
    if (feasible) {
      EXPECT_NEAR(std::stod(rows[k][2]), std::stod(paper[k][2]), 1e-12);
    }
  }
}

TEST_F(SweepCli, ReportOneAndThreeAxes) {
  const std::string one = write("one.toml", "[sweep]\naxes = [ { key = \"gait.s\", values = [0.06, 0.30, 0.9] } ]\n");
  ASSERT_EQ(run({"sweep", one, "-o", path("one.h5"), "-q"}).code, 0);
  Result r = run({"report", path("one.h5")});
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(words(r.out), (std::vector<std::string>{"gait.s", "V", "0.06", "0.030", "0.3", "0.079", "0.9", "-"}))
      << r.out;
  ASSERT_EQ(run({"sweep", kPaper + "/table3.toml", "-o", path("t3.h5"), "-q"}).code, 0);
  r = run({"report", path("t3.h5")});
  ASSERT_EQ(r.code, 0);
  // Three axes: a first line says what the table shows (the best V over the last two axes).
  const std::string said = r.out.substr(0, r.out.find('\n'));
  EXPECT_EQ(said, "best V [m/s] over gait.s and gait.x2 for each robot.l2 ('-': none feasible)");
  const auto w = words(r.out.substr(said.size()));
  ASSERT_EQ(w.size(), 4u * 8u) << r.out;  // header + one row per l2
  EXPECT_EQ(std::vector<std::string>(w.begin(), w.begin() + 4),
            (std::vector<std::string>{"robot.l2", "gait.s", "gait.x2", "V"}));
  // l2 = 0.15: best at s = 0.30, x2 = 0.12, V = 0.087 (Table 3).
  EXPECT_EQ(std::vector<std::string>(w.begin() + 8, w.begin() + 12),
            (std::vector<std::string>{"0.15", "0.3", "0.12", "0.087"}));
  EXPECT_EQ(run({"report", path("nothing.h5")}).code, 2);
}

// ---- per-design values of the stored trajectories ----------------------------------------------

namespace {
template <class T>
std::vector<T> read_h5(hid_t f, const std::string& name, hid_t type, std::vector<hsize_t>* dims = nullptr) {
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  if (ds < 0) return {};
  hid_t space = H5Dget_space(ds);
  std::vector<hsize_t> d(std::size_t(H5Sget_simple_extent_ndims(space)));
  H5Sget_simple_extent_dims(space, d.data(), nullptr);
  std::vector<T> v(std::size_t(H5Sget_simple_extent_npoints(space)));
  if (!v.empty()) H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  if (dims) *dims = d;
  H5Sclose(space);
  H5Dclose(ds);
  return v;
}

std::vector<std::string> read_h5_strings(hid_t f, const std::string& name) {
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(ds, 0) << name;
  if (ds < 0) return {};
  hid_t type = H5Dget_type(ds), space = H5Dget_space(ds);
  EXPECT_GT(H5Tis_variable_str(type), 0) << name << ": variable-length strings (what netCDF-4 reads)";
  std::vector<char*> p(std::size_t(H5Sget_simple_extent_npoints(space)), nullptr);
  if (!p.empty()) H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  std::vector<std::string> out;
  for (char* c : p) out.emplace_back(c ? c : "");
  if (!p.empty()) H5Dvlen_reclaim(type, space, H5P_DEFAULT, p.data());
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  return out;
}

bool same_value(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }
}  // namespace

TEST_F(SweepCli, TrajectoriesCarryTheValuesEachDesignWasEvaluatedWith) {
  const std::string j = write("values.toml", R"(
[robot]
d = 0.11
a2 = 0.07
[mass]
m2 = 1.2
[gait]
lift = 0.04
tau_ratio = 0.05
[solver]
samples = 20
[sweep]
axes = [
  { key = "robot.l2", values = [0.13, 0.16] },
  { key = "gait.s", values = [0.1, 0.2, 0.3] },
  { key = "gait.x2", values = [0.0, 0.05, 0.1] },
]
[output]
trajectories = "all"
)");
  Result r = run({"sweep", j, "-o", path("v.h5"), "-q", "--set", "env.mu=0.8"});
  ASSERT_EQ(r.code, 0) << r.err;
  // Shards merged: the same values (computed at the merge from the job), byte for byte.
  for (const char* k : {"1/2", "2/2"}) {
    Result s = run({"sweep", j, "--shard", k, "-o", path(std::string("v") + k[0] + ".h5"), "-q", "--set", "env.mu=0.8"});
    ASSERT_EQ(s.code, 0) << s.err;
  }
  ASSERT_EQ(run({"merge", path("vm.h5"), path("v2.h5"), path("v1.h5"), "-q"}).code, 0);
  expect_same_datasets(path("v.h5"), path("vm.h5"));
  EXPECT_TRUE(datasets(path("vm.h5")).count("trajectories/design_values"));
  hid_t f = H5Fopen(path("v.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const std::vector<std::string> axes{"robot.l2", "gait.s", "gait.x2"};
  std::vector<std::vector<double>> axis_values;
  for (const auto& a : axes) axis_values.push_back(read_h5<double>(f, a, H5T_NATIVE_DOUBLE));
  const auto keys = read_h5_strings(f, "trajectories/parameter");
  const auto derived = read_h5_strings(f, "trajectories/derived");
  std::vector<hsize_t> vdims, ddims, gdims;
  const auto values = read_h5<double>(f, "trajectories/design_values", H5T_NATIVE_DOUBLE, &vdims);
  const auto dvalues = read_h5<double>(f, "trajectories/derived_values", H5T_NATIVE_DOUBLE, &ddims);
  const auto design = read_h5<std::int64_t>(f, "trajectories/design", H5T_NATIVE_INT64);
  const auto grid_index = read_h5<std::int64_t>(f, "trajectories/grid_index", H5T_NATIVE_INT64, &gdims);
  H5Fclose(f);

  const auto table = pw::parameter_table();
  ASSERT_EQ(keys.size(), table.size());
  for (std::size_t p = 0; p < table.size(); ++p) EXPECT_EQ(keys[p], table[p].key);
  EXPECT_EQ(derived, (std::vector<std::string>{"h", "lift", "a2", "b2", "I2"}));
  const std::size_t K = design.size(), P = keys.size();
  ASSERT_GT(K, 0u);
  ASSERT_EQ(vdims, (std::vector<hsize_t>{K, P}));
  ASSERT_EQ(ddims, (std::vector<hsize_t>{K, 5}));
  ASSERT_EQ(gdims, (std::vector<hsize_t>{K, 3}));
  auto col = [&](const std::string& key) {
    return std::size_t(std::find(keys.begin(), keys.end(), key) - keys.begin());
  };

  // The job (text and --set) on the paper's defaults; each design adds its axis values.
  pw::Design base;
  for (auto [key, v] : std::vector<std::pair<std::string, double>>{
           {"robot.d", 0.11}, {"robot.a2", 0.07}, {"mass.m2", 1.2}, {"gait.lift", 0.04}, {"gait.tau_ratio", 0.05}, {"solver.samples", 20},
           {"env.mu", 0.8}})
    pw::find_parameter(key)->set(base, v);
  for (std::size_t i = 0; i < K; ++i) {
    const double* row = &values[i * P];
    pw::Design want = base;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const double v = axis_values[a][std::size_t(grid_index[i * 3 + a])];
      pw::find_parameter(axes[a])->set(want, v);
      EXPECT_EQ(row[col(axes[a])], v) << "design " << design[i] << " " << axes[a];
    }
    for (int k = 0; k < 4; ++k)
      EXPECT_EQ(row[col("gait.x2[" + std::to_string(k) + "]")], row[col("gait.x2")]) << design[i];
    EXPECT_EQ(row[col("mass.m2")], 1.2);
    EXPECT_EQ(row[col("env.mu")], 0.8);
    EXPECT_EQ(row[col("robot.a2")], 0.07);
    EXPECT_EQ(row[col("gait.lift")], 0.04);
    EXPECT_TRUE(std::isnan(row[col("mass.I2")]));  // derived, not set
    EXPECT_TRUE(std::isnan(row[col("robot.b2")]));
    for (std::size_t p = 0; p < P; ++p)
      EXPECT_TRUE(same_value(row[p], table[p].get(want))) << "design " << design[i] << " " << keys[p];
    const pw::Model m = pw::make_model(want);
    const double* dv = &dvalues[i * 5];
    EXPECT_EQ(dv[0], m.h);
    EXPECT_EQ(dv[0], 0.375 - 0.11);
    EXPECT_EQ(dv[1], 0.04);
    EXPECT_EQ(dv[2], 0.07);
    EXPECT_EQ(dv[3], 0.0);
    EXPECT_EQ(dv[4], m.I2);
    EXPECT_EQ(dv[4], 1.2 * want.l2 * want.l2 / 3);
  }
}

// ---- shards and merge ----------------------------------------------------------------------

TEST_F(SweepCli, FourShardsMergeIntoTheOneMachineFile) {
  const std::string j = write("grid.toml", kGrid + "[output]\ntrajectories = \"best\"\nbest = 5\n");
  ASSERT_EQ(run({"sweep", j, "-o", path("one.h5"), "-q"}).code, 0);
  std::vector<std::string> shards;
  for (int k : {3, 1, 4, 2}) {
    const std::string s = path("s" + std::to_string(k) + ".h5");
    Result r = run({"sweep", j, "--shard", std::to_string(k) + "/4", "-o", s, "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
    shards.push_back(s);
  }
  std::vector<std::string> args{"merge", path("merged.h5")};
  args.insert(args.end(), shards.begin(), shards.end());
  Result m = run(args);
  ASSERT_EQ(m.code, 0) << m.err;
  expect_same_datasets(path("one.h5"), path("merged.h5"));
  auto a = root_attributes(path("one.h5")), b = root_attributes(path("merged.h5"));
  for (const char* timing : {"created_utc", "history", "run_seconds", "compute_seconds", "write_seconds", "designs_per_second"}) {
    EXPECT_TRUE(a.count(timing) && b.count(timing)) << timing;
    a.erase(timing);
    b.erase(timing);
  }
  EXPECT_EQ(a, b);

  // Re-runnable: refused without --force, replaced with it.
  EXPECT_EQ(run(args).code, 2);
  args.push_back("--force");
  EXPECT_EQ(run(args).code, 0);

  // Missing and duplicate shards.
  Result miss = run({"merge", path("m2.h5"), shards[0], shards[1], shards[2]});
  EXPECT_EQ(miss.code, 2);
  EXPECT_NE(miss.err.find("missing shard(s) 2/4"), std::string::npos) << miss.err;
  Result dup = run({"merge", path("m2.h5"), shards[0], shards[1], shards[2], shards[3], shards[0]});
  EXPECT_EQ(dup.code, 2);
  EXPECT_NE(dup.err.find("duplicate shard 3/4"), std::string::npos) << dup.err;
  // A shard of another job (one override more).
  const std::string other = path("other2.h5");
  ASSERT_EQ(run({"sweep", j, "--shard", "2/4", "-o", other, "-q", "--set", "solver.dv=0.002"}).code, 0);
  Result mix = run({"merge", path("m2.h5"), shards[0], shards[1], shards[2], other});
  EXPECT_EQ(mix.code, 2);
  EXPECT_NE(mix.err.find("different job"), std::string::npos) << mix.err;
  EXPECT_NE(mix.err.find("other2.h5"), std::string::npos) << mix.err;
  // An unfinished shard (its chunk directory only) and a file that is not a shard.
  fs::create_directories(path("s5.h5.chunks"));
  Result unf = run({"merge", path("m2.h5"), shards[0], shards[1], shards[2], path("s5.h5")});
  EXPECT_EQ(unf.code, 2);
  EXPECT_NE(unf.err.find("unfinished"), std::string::npos) << unf.err;
  Result notshard = run({"merge", path("m2.h5"), shards[0], shards[1], shards[2], path("one.h5")});
  EXPECT_EQ(notshard.code, 2);
  EXPECT_NE(notshard.err.find("one.h5"), std::string::npos) << notshard.err;
  EXPECT_FALSE(fs::exists(path("m2.h5")));
}

// ---- interruption ----------------------------------------------------------------------------

const std::string& kLong = pw_test::kLongSweep;

// One test (one reference run): SIGKILL three times, then SIGINT, each resumed.
class SweepInterrupt : public SweepCli {
 protected:
  std::string long_job() const { return write("long.toml", kLong); }  // same text: same fingerprint
  std::string ref() const { return path("ref.h5"); }
  double make_reference() const {
    Result r = run({"sweep", long_job(), "-o", ref(), "-q", "-j", "2"});
    EXPECT_EQ(r.code, 0) << r.err;
    return r.seconds;
  }
  void sigkills(double ref_seconds) const;
  void sigint() const;
};

TEST_F(SweepInterrupt, SigkillAndSigintThenResumeGiveTheUninterruptedFile) {
  const double seconds = make_reference();
  ASSERT_TRUE(fs::exists(ref()));
  {
    SCOPED_TRACE("SIGKILL");
    sigkills(seconds);
  }
  {
    SCOPED_TRACE("SIGINT");
    sigint();
  }
}

void SweepInterrupt::sigkills(double ref_seconds) const {
  const std::string j = long_job(), out = path("k.h5");
  // Kill times relative to the reference run (sooner where a run finishes first).
  (void)ref_seconds;
  std::mt19937 rng(pw_test::test_seed());
  const int n_chunks = int(pw::h5::get_attr<std::uint64_t>(pw::h5::open_file(ref()), "n_chunks").value_or(0));
  ASSERT_GE(n_chunks, 4);
  const int killed = pw_test::sigkill_at_hooked_points({"sweep", j, "-o", out, "-q", "-j", "2"}, out, dir_, n_chunks, 3,
                                                       rng, [&](const std::string& f) { pw_test::flip_bytes(f, rng); });
  ASSERT_EQ(killed, 3);
  std::size_t chunk_files = 0;
  if (fs::exists(out + ".chunks"))
    for (const auto& e : fs::directory_iterator(out + ".chunks")) chunk_files += e.path().filename().string().rfind("chunk-", 0) == 0;
  Result r = run({"sweep", j, "-o", out, "-j", "2", "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  if (chunk_files > 0) {
    EXPECT_NE(r.err.find("reused from an earlier run"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(out + ".chunks"));
  expect_same_datasets(ref(), out);
}

void SweepInterrupt::sigint() const {
  const std::string j = long_job(), out = path("i.h5");
  // A run that stops itself (the test hook's "stop") after its first chunk file, then waits for
  // SIGINT: a second run on the same output meanwhile is refused.
  pid_t pid = start_pipewalker({"sweep", j, "-o", out, "-j", "2"}, dir_ / "o.txt", dir_ / "e.txt", {},
                               pw_test::hook("signal-after-chunk=1"));
  const int code = wait_code(pid);
  const std::string err = slurp(dir_ / "e.txt");
  ASSERT_EQ(code, 130) << err;
  {  // A run holding the directory's lock (as a live run does): a second run is refused.
    const int fd = ::open((out + ".chunks/LOCK").c_str(), O_RDWR);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
    Result busy = run({"sweep", j, "-o", out, "-q", "--resume"});
    ::close(fd);
    EXPECT_EQ(busy.code, 2);
    EXPECT_NE(busy.err.find("another pipewalker run is writing"), std::string::npos) << busy.err;
  }
  EXPECT_NE(err.find("--resume"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(out + ".chunks/MANIFEST"));

  // Without --resume: refused, pointing at --resume; nothing touched.
  Result again = run({"sweep", j, "-o", out, "-q"});
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("use --resume to continue or --force to start over"), std::string::npos) << again.err;
  // Resuming with another job: refused.
  std::string changed = kLong;
  changed.replace(changed.find("samples = 20"), 12, "samples = 21");
  const std::string other = write("other.toml", changed);
  Result wrong = run({"sweep", other, "-o", out, "-q", "--resume"});
  EXPECT_EQ(wrong.code, 2);
  EXPECT_NE(wrong.err.find("different job"), std::string::npos) << wrong.err;
  Result wrong_set = run({"sweep", j, "-o", out, "-q", "--resume", "--set", "solver.dv=0.002"});
  EXPECT_EQ(wrong_set.code, 2);
  ASSERT_TRUE(fs::exists(out + ".chunks/chunk-00000000.h5"));

  Result r = run({"sweep", j, "-o", out, "--resume"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("reused from an earlier run"), std::string::npos) << r.err;
  expect_same_datasets(ref(), out);
  // A finished run resumed again: nothing to do.
  EXPECT_EQ(run({"sweep", j, "-o", out, "-q", "--resume"}).code, 0);
}

}  // namespace

namespace {

// An interrupted merge (SIGTERM while it writes) leaves neither its output nor a partial file.
TEST_F(SweepCli, InterruptedMergeLeavesNoPartialFile) {
  const std::string j = write("traj.toml", R"(
[sweep]
axes = [ { key = "gait.s", from = 0.02, to = 0.30, step = 0.008 }, { key = "gait.x2", from = -0.10, to = 0.12, step = 0.008 } ]
[output]
trajectories = "all"
)");
  for (const char* k : {"1/2", "2/2"}) {
    Result r = run({"sweep", j, "--shard", k, "-o", path(std::string("s") + k[0] + ".h5"), "-q"});
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const std::string out = path("merged.h5");
  Result full = run({"merge", out, path("s1.h5"), path("s2.h5"), "-q"});
  ASSERT_EQ(full.code, 0) << full.err;
  fs::remove(out);
  // SIGTERM once the merge has copied 2 chunks (the test hook)
  pid_t pid = start_pipewalker({"merge", out, path("s1.h5"), path("s2.h5"), "-q"}, dir_ / "o.txt", dir_ / "e.txt", {},
                               pw_test::hook("signal-in-assembly=2:TERM"));
  const int code = wait_code(pid);
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".part-"), std::string::npos) << e.path();
  EXPECT_EQ(code, 128 + SIGTERM) << slurp(dir_ / "e.txt");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
