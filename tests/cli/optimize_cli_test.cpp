// `pipewalker optimize` end to end, and the sweep reader behind --from.
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

#include "io/job.hpp"
#include "io/optimize_file.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file.hpp"
#include "tests/support/h5_read.hpp"

namespace {

namespace fs = std::filesystem;

const std::string kOptimum = PIPEWALKER_SOURCE_DIR "/configs/paper/optimum.toml";

using CliRun = pw_test::CliResult;
using pw_test::json_value;
using pw_test::kExe;

using pw_test::read_doubles;
double read_double_attr(hid_t o, const std::string& name) { return pw_test::attr_double(o, name); }
std::string read_string_attr(hid_t o, const std::string& name) { return pw_test::attr_string(o, name); }

// A real sweep file of axes robot.l2 (2) x gait.s (2) x gait.x2 (3) with the given V (NaN:
// infeasible), written by the sweep file writer.
void write_fake_sweep(const std::string& path, const std::vector<double>& V) {
  const pw::Job job = pw::parse_job("", "fake.toml");
  pw::SweepMeta meta;
  meta.fingerprint = pw::job_fingerprint(job);
  meta.n_designs = 12;
  meta.chunk_size = 256;
  meta.n_chunks = 1;
  meta.axes = {{"robot.l2", {0.23, 0.25}}, {"gait.s", {0.12, 0.18}}, {"gait.x2", {0.12, 0.15, 0.18}}};
  meta.mode = "exact";
  meta.trajectories = "none";
  meta.n_samples = 101;
  meta.v_max = 10;
  pw::SweepColumns c;
  c.resize(12);
  for (std::size_t i = 0; i < 12; ++i) {
    const bool ok = !std::isnan(V[i]);
    c.V[i] = V[i];
    c.V_exact[i] = std::nan("");
    c.feasible[i] = ok ? 1 : 0;
    c.status[i] = ok ? 0 : 1;
    c.binding_leg[i] = 0;
    c.binding_joint[i] = -1;
    c.binding_condition[i] = 0;
    c.binding_phase[i] = std::nan("");
  }
  pw::write_file_atomically(path, true, [&](hid_t f) {
    pw::SweepFileWriter w(f, job, meta);
    w.write(0, c);
    w.finish({});
  });
}

class OptimizeCli : public pw_test::ScratchTest {
 protected:
  OptimizeCli() : ScratchTest("pw_optim_cli_") {}
  CliRun run(const std::string& args, const fs::path& cwd = {}) const { return pw_test::run_pipewalker(dir_, args, cwd); }
};

TEST_F(OptimizeCli, PaperProblemJsonAndFile) {
  const fs::path out = dir_ / "opt.h5";
  const CliRun r = run("optimize '" + kOptimum + "' -o '" + out.string() + "' --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const double V_exact = json_value(r.out, "V_exact"), V = json_value(r.out, "V");
  EXPECT_GT(V_exact, 0.259);  // well above Table 3's grid optimum 0.245 (Nelder-Mead: 0.259236)
  EXPECT_LE(V, V_exact);
  EXPECT_GT(V, V_exact - 0.001 - 1e-12);
  const nlohmann::json js = nlohmann::json::parse(r.out);
  EXPECT_TRUE(js["point"].contains("robot.l2")) << r.out;
  EXPECT_GE(js["binding"]["leg"].get<int>(), 1) << r.out;  // legs 1..8, as in the text
  EXPECT_EQ(js["units"]["robot.l2"], "m") << r.out;
  // Starts are numbered 1.. as in the text output ("best start N").
  ASSERT_EQ(js["starts"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(js["starts"][i]["start_index"].get<std::size_t>(), i + 1);
  const int best = js["best_start"].get<int>();
  EXPECT_GE(best, 1);
  EXPECT_LE(best, 4);
  EXPECT_EQ(js["starts"][std::size_t(best - 1)]["end_V_exact"].get<double>(), V_exact);
  EXPECT_GT(json_value(r.out, "evaluations"), 0);
  std::printf("[ optimize ] %s", r.out.substr(0, r.out.find(",\"method\"")).c_str());
  std::printf("}\n");

  pw::h5::Handle f = pw::h5::open_file(out.string());
  EXPECT_EQ(read_string_attr(f, "kind"), "optimize");
  pw::h5::Handle g = pw::h5::open_group(f, "optimum");
  EXPECT_EQ(read_string_attr(g, "method"), "neldermead");
  EXPECT_EQ(read_string_attr(g, "variables"), "robot.l2\ngait.s\ngait.x2");
  EXPECT_DOUBLE_EQ(read_double_attr(g, "V_exact"), V_exact);
  EXPECT_DOUBLE_EQ(read_double_attr(g, "V"), V);
  EXPECT_DOUBLE_EQ(read_double_attr(g, "point.robot.l2"), json_value(r.out, "robot.l2"));
  std::vector<hsize_t> dims;
  const auto sp = read_doubles(g, "start_points", &dims);
  ASSERT_EQ(dims, (std::vector<hsize_t>{4, 3}));
  EXPECT_EQ(sp[0], 0.25);
  EXPECT_EQ(sp[1], 0.12);
  EXPECT_EQ(sp[2], 0.15);
  read_doubles(g, "end_points", &dims);
  EXPECT_EQ(dims, (std::vector<hsize_t>{4, 3}));
  const auto sv = read_doubles(g, "start_V_exact"), ev = read_doubles(g, "end_V_exact");
  ASSERT_EQ(sv.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_GE(ev[i], sv[i]);
  const auto hist = read_doubles(g, "history_V_exact"), hs = read_doubles(g, "history_start");
  EXPECT_EQ(hist.size(), hs.size());
  EXPECT_EQ(double(hist.size()), json_value(r.out, "evaluations"));
  for (double h : hist) {
    if (!std::isnan(h)) {
      EXPECT_LE(h, V_exact);
    }
  }
  // The optimize group's coordinate of its variables (their keys) and the path of every
  // evaluation: its design vector, row by row beside history_V_exact.
  EXPECT_EQ(pw::h5::read_strings(g, "variable"), (std::vector<std::string>{"robot.l2", "gait.s", "gait.x2"}));
  std::vector<hsize_t> pdims;
  const auto path = read_doubles(g, "history_points", &pdims);
  ASSERT_EQ(pdims, (std::vector<hsize_t>{hist.size(), 3}));
  EXPECT_EQ(path[0], sp[0]);  // the first evaluation is the first start
  EXPECT_EQ(path[1], sp[1]);
  std::size_t at_best = 0;
  for (std::size_t e = 0; e < hist.size(); ++e)
    if (hist[e] == V_exact && path[e * 3] == json_value(r.out, "robot.l2")) ++at_best;
  EXPECT_GE(at_best, 1u);  // the optimum is on the path
  pw::h5::Handle step = pw::h5::open_group(g, "step");
  EXPECT_DOUBLE_EQ(read_double_attr(step, "speed"), V);
  EXPECT_DOUBLE_EQ(read_double_attr(step, "design.robot.l2"), json_value(r.out, "robot.l2"));
  std::vector<hsize_t> tdims;
  read_doubles(step, "torque", &tdims);
  EXPECT_EQ(tdims, (std::vector<hsize_t>{101, 8, 2}));
}

TEST_F(OptimizeCli, HumanOutputAndRefusals) {
  const fs::path out = dir_ / "opt.h5";
  CliRun r = run("optimize '" + kOptimum + "' -o '" + out.string() + "'");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("start 1 (starts[0])"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("evaluations"), std::string::npos);
  EXPECT_NE(r.out.find("best       start"), std::string::npos);
  std::printf("%s", r.out.c_str());

  r = run("optimize '" + kOptimum + "' -o '" + out.string() + "'");  // exists, no --force
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;

  r = run("optimize '" + std::string(PIPEWALKER_SOURCE_DIR) + "/configs/paper/example1.toml' -o '" +
          (dir_ / "x.h5").string() + "'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("[optimize]"), std::string::npos) << r.err;

  // Every start infeasible and not movable: (3.12) broken by a fixed l1 with l2 at its bound.
  r = run("optimize '" + kOptimum + "' -o '" + (dir_ / "y.h5").string() +
          "' --set robot.l1=0.01 --set 'optimize.starts=[[0.25, 0.12, 0.15]]'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("no start could be refined"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(3.12)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "y.h5"));
}

TEST_F(OptimizeCli, DefaultOutputUnderResults) {
  const fs::path job = dir_ / "myjob.toml";
  fs::copy_file(kOptimum, job);
  CliRun r = run("optimize myjob.toml --set 'optimize.starts=[[0.25, 0.12, 0.15]]'", dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir_ / "results" / "myjob.h5"));
  r = run("optimize myjob.toml", dir_);
  EXPECT_EQ(r.code, 2);
  r = run("optimize myjob.toml --force --set 'optimize.starts=[[0.25, 0.12, 0.15]]'", dir_);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(OptimizeCli, FromSweepFile) {
  // Grid (l2, s, x2) in C order; best V at index 1*6 + 0*3 + 1 = 7 (0.25, 0.12, 0.15), then 10.
  std::vector<double> V(12, 0.1);
  V[3] = std::nan("");
  V[7] = 0.24;
  V[10] = 0.2;
  V[4] = 0.2;  // ties with 10: lower index first
  const fs::path sweep = dir_ / "sweep.h5";
  write_fake_sweep(sweep.string(), V);
  const fs::path out = dir_ / "opt.h5";
  const CliRun r = run("optimize '" + kOptimum + "' --from '" + sweep.string() + "' -o '" + out.string() +
                    "' --set optimize.best=3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["starts"][0]["origin"], "sweep design 7, V = 0.24 m/s") << r.out;
  pw::h5::Handle f = pw::h5::open_file(out.string());
  pw::h5::Handle g = pw::h5::open_group(f, "optimum");
  std::vector<hsize_t> dims;
  const auto sp = read_doubles(g, "start_points", &dims);
  ASSERT_EQ(dims, (std::vector<hsize_t>{3, 3}));
  const std::vector<double> expect{0.25, 0.12, 0.15, 0.23, 0.18, 0.15, 0.25, 0.18, 0.15};
  for (std::size_t i = 0; i < expect.size(); ++i) EXPECT_DOUBLE_EQ(sp[i], expect[i]) << i;
  EXPECT_EQ(read_string_attr(g, "starts_from"), sweep.string());

  // The sweep file itself as output is refused; so is a file that is not a sweep.
  CliRun r2 = run("optimize '" + kOptimum + "' --from '" + sweep.string() + "' -o '" + sweep.string() + "' --force");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("--from"), std::string::npos) << r2.err;
  r2 = run("optimize '" + kOptimum + "' --from '" + out.string() + "' -o '" + (dir_ / "z.h5").string() + "'");
  EXPECT_EQ(r2.code, 2);
  EXPECT_NE(r2.err.find("expected a sweep file"), std::string::npos) << r2.err;
}

TEST_F(OptimizeCli, ReadSweepBest) {
  std::vector<double> V(12, std::nan(""));
  V[11] = 0.3;
  V[0] = 0.1;
  V[5] = 0.3;  // tie with 11 (no V_exact): lower index first
  const fs::path sweep = dir_ / "sweep.h5";
  write_fake_sweep(sweep.string(), V);
  const pw::SweepBest b = pw::read_sweep_best(sweep.string(), 10);
  EXPECT_EQ(b.axes, (std::vector<std::string>{"robot.l2", "gait.s", "gait.x2"}));
  EXPECT_EQ(b.n_designs, 12u);
  ASSERT_EQ(b.designs.size(), 3u);  // only finite V
  EXPECT_EQ(b.designs[0].index, 5u);
  EXPECT_EQ(b.designs[1].index, 11u);
  EXPECT_EQ(b.designs[2].index, 0u);
  EXPECT_EQ(b.designs[0].axis_values, (std::vector<double>{0.23, 0.18, 0.18}));  // 5 = (0, 1, 2)
  EXPECT_EQ(b.designs[1].axis_values, (std::vector<double>{0.25, 0.18, 0.18}));  // 11 = (1, 1, 2)
  EXPECT_EQ(pw::read_sweep_best(sweep.string(), 1).designs.size(), 1u);
  EXPECT_THROW(pw::read_sweep_best((dir_ / "missing.h5").string(), 1), pw::InputError);
}

}  // namespace
