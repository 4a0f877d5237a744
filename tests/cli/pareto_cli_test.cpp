// `pipewalker pareto` end to end: the same front for any -j, a run killed after generation K and
// resumed ends in the uninterrupted front, /pareto's contents, and the refusals (exit 2).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "io/hdf5.hpp"
#include "tests/support/cli_support.hpp"
#include "tests/support/h5_read.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kJob = R"([define]
motor = 1.0
"drives.hip.current_torque" = "43 * define.motor"
"drives.hip.stall_torque" = "276 * define.motor"
"drives.knee.current_torque" = "22 * define.motor"
"drives.knee.stall_torque" = "138 * define.motor"
[pareto]
objectives = [ { expr = "V_exact", sense = "maximize" }, { expr = "define.motor", sense = "minimize" } ]
variables = [
  { key = "define.motor", lower = 0.2, upper = 2.0 },
  { key = "gait.s", lower = 0.02, upper = 0.60 },
  { key = "gait.x2", lower = -0.30, upper = 0.30 },
]
constraints = [ { expr = "V_exact", min = 0.01 } ]
population = 24
generations = 12
seed = 7
)";

// Equal element for element, NaN equal to NaN (outputs such as binding_phase are NaN without a binding).
bool same(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

class ParetoCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pw_pareto_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "front.toml") << kJob;
  }
  void TearDown() override { fs::remove_all(dir_); }
  pw_test::CliResult run(const std::string& args) {
    return pw_test::run_pipewalker(dir_, args, dir_);
  }
  pw_test::CliResult run_env(const std::string& env, const std::string& args) {
    const std::string err = (dir_ / "stderr.txt").string();
    const auto s = pw_test::read_command("cd '" + dir_.string() + "' && " + env + " '" + pw_test::kExe + "' " + args +
                                         " 2>'" + err + "'");
    return {s.code, s.out, pw_test::slurp(err)};
  }
  fs::path dir_;
};

TEST_F(ParetoCli, SameFrontForAnyThreadCount) {
  const auto a = run("pareto front.toml -o a.h5 -j 1 -q --json");
  const auto b = run("pareto front.toml -o b.h5 -j 2 -q --json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  const json ja = json::parse(a.out), jb = json::parse(b.out);
  ASSERT_FALSE(ja["front"].empty());
  EXPECT_EQ(ja["front"].dump(), jb["front"].dump());
  EXPECT_EQ(ja["evaluations"], 24 * 13);
  // Each front entry: the point by variable key, the objectives by their expressions.
  const json& f0 = ja["front"][0];
  EXPECT_TRUE(f0["point"].contains("define.motor") && f0["point"].contains("gait.s") && f0["point"].contains("gait.x2"));
  EXPECT_TRUE(f0["objectives"].contains("V_exact") && f0["objectives"].contains("define.motor"));
  // The file's datasets are equal too.
  pw::h5::Handle fa = pw::h5::open_file((dir_ / "a.h5").string()), fb = pw::h5::open_file((dir_ / "b.h5").string());
  for (const char* d : {"pareto/points", "pareto/objective_values", "pareto/violation", "pareto/hypervolume"})
    EXPECT_TRUE(same(pw_test::read_doubles(fa, d), pw_test::read_doubles(fb, d))) << d;
}

TEST_F(ParetoCli, KilledAfterAGenerationAndResumedEndsInTheSameFront) {
  const auto whole = run("pareto front.toml -o whole.h5 -q --json");
  ASSERT_EQ(whole.code, 0) << whole.err;
  for (int k : {0, 5}) {
    const std::string out = "part" + std::to_string(k) + ".h5";
    const auto killed = run_env("PIPEWALKER_TEST_PARETO_KILL_AFTER=" + std::to_string(k), "pareto front.toml -o " + out + " -q --json");
    EXPECT_NE(killed.code, 0);
    EXPECT_TRUE(fs::exists(dir_ / (out + ".checkpoint"))) << k;
    EXPECT_FALSE(fs::exists(dir_ / out));
    // Without --resume the interrupted run is not thrown away.
    const auto refused = run("pareto front.toml -o " + out + " -q");
    EXPECT_EQ(refused.code, 2);
    EXPECT_NE(refused.err.find("--resume continues it"), std::string::npos) << refused.err;
    const auto resumed = run("pareto front.toml -o " + out + " -q --json --resume -j 2");
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_EQ(json::parse(resumed.out)["front"].dump(), json::parse(whole.out)["front"].dump()) << k;
    EXPECT_EQ(json::parse(resumed.out)["evaluations"], json::parse(whole.out)["evaluations"]);
    EXPECT_FALSE(fs::exists(dir_ / (out + ".checkpoint")));
    EXPECT_FALSE(fs::exists(dir_ / (out + ".checkpoint-log")));
    pw::h5::Handle a = pw::h5::open_file((dir_ / "whole.h5").string()), b = pw::h5::open_file((dir_ / out).string());
    for (const char* d : {"pareto/points", "pareto/objective_values", "pareto/output_values", "pareto/hypervolume"})
      EXPECT_TRUE(same(pw_test::read_doubles(a, d), pw_test::read_doubles(b, d))) << d;
  }
  // A checkpoint of another job is refused.
  run_env("PIPEWALKER_TEST_PARETO_KILL_AFTER=2", "pareto front.toml -o other.h5 -q");
  const auto other = run("pareto front.toml -o other.h5 -q --resume --set pareto.seed=8");
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("another job"), std::string::npos) << other.err;
}

TEST_F(ParetoCli, EveryMethodIsThreadCountFreeAndResumable) {
  // MOEA/D (one design at a time) and NSPSO (no velocity memory: pagmo does not checkpoint it).
  for (const std::string method : {"moead", "nspso"}) {
    const std::string set = " --set 'pareto.method=\"" + method + "\"'";
    const auto a = run("pareto front.toml -o " + method + "1.h5 -q --json -j 1" + set);
    const auto b = run("pareto front.toml -o " + method + "2.h5 -q --json -j 2" + set);
    ASSERT_EQ(a.code, 0) << a.err;
    ASSERT_EQ(b.code, 0) << b.err;
    EXPECT_EQ(json::parse(a.out)["front"].dump(), json::parse(b.out)["front"].dump()) << method;
    run_env("PIPEWALKER_TEST_PARETO_KILL_AFTER=4", "pareto front.toml -o " + method + "k.h5 -q" + set);
    const auto r = run("pareto front.toml -o " + method + "k.h5 -q --json --resume" + set);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(json::parse(r.out)["front"].dump(), json::parse(a.out)["front"].dump()) << method;
  }
}

TEST_F(ParetoCli, FileHoldsEveryDesignTheFrontAndTheHypervolume) {
  const auto r = run("pareto front.toml -o f.h5 -q --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  pw::h5::Handle f = pw::h5::open_file((dir_ / "f.h5").string());
  std::vector<hsize_t> dims;
  const auto points = pw_test::read_doubles(f, "pareto/points", &dims);
  ASSERT_EQ(dims, (std::vector<hsize_t>{24 * 13, 3}));
  const auto rank = pw_test::read_doubles(f, "pareto/rank");
  const auto viol = pw_test::read_doubles(f, "pareto/violation");
  const auto objs = pw_test::read_doubles(f, "pareto/objective_values");
  const auto front = pw_test::read_doubles(f, "pareto/front_evaluation");
  ASSERT_EQ(front.size(), j["front"].size());
  for (std::size_t i = 0; i < front.size(); ++i) {
    const auto e = std::size_t(front[i]);
    EXPECT_EQ(rank[e], 0);
    EXPECT_EQ(viol[e], 0);
    EXPECT_EQ(objs[e * 2], j["front"][i]["objectives"]["V_exact"].get<double>());
    EXPECT_EQ(points[e * 3], j["front"][i]["point"]["define.motor"].get<double>());
    EXPECT_GE(objs[e * 2], 0.01);  // the constraint holds on the front
  }
  // No feasible design dominates a front design.
  for (std::size_t i = 0; i < rank.size(); ++i) {
    if (viol[i] > 0) {
      EXPECT_EQ(rank[i], -1);
      continue;
    }
    for (double fe : front) {
      const auto e = std::size_t(fe);
      const bool dominates = objs[i * 2] >= objs[e * 2] && objs[i * 2 + 1] <= objs[e * 2 + 1] &&
                             (objs[i * 2] > objs[e * 2] || objs[i * 2 + 1] < objs[e * 2 + 1]);
      EXPECT_FALSE(dominates) << i << " dominates " << e;
    }
  }
  const auto hv = pw_test::read_doubles(f, "pareto/hypervolume");
  ASSERT_EQ(hv.size(), 13u);
  for (std::size_t g = 1; g < hv.size(); ++g) EXPECT_GE(hv[g], hv[g - 1]);  // the front so far only grows
  EXPECT_GT(hv.back(), 0);
}

TEST_F(ParetoCli, BadJobsExit2NamingTheCulprit) {
  struct Case {
    std::string set, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"'pareto.objectives=[{ expr = \"V_exact\" }]'", "expected 2 or 3 objectives"},
           {"pareto.population=30", "multiple of 4"},
           {"'pareto.objectives=[{ expr = \"V_exakt\" }, { expr = \"define.motor\", sense = \"minimize\" }]'", "unknown name 'V_exakt'"},
           {"'pareto.variables=[{ key = \"drives.hip.current_torque\", lower = 1.0, upper = 2.0 }]'", "derived by [define] and also varied"},
           {"'pareto.constraints=[{ expr = \"V_exact\" }]'", "expected 'min', 'max' or both"},
       }) {
    const auto r = run("pareto front.toml -o x.h5 -q --set " + c.set);
    EXPECT_EQ(r.code, 2) << c.set;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.set << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
  }
  const auto shard = run("pareto front.toml -o x.h5 -q --shard 1/2");
  EXPECT_EQ(shard.code, 2);
}

// pagmo2 comes in a module of its own (optim/pareto_module.hpp), loaded by `pareto` alone: other
// commands never load libpagmo (and its 60-70 ms of static initialisation).
TEST_F(ParetoCli, PagmoIsLoadedByParetoAlone) {
  std::ofstream(dir_ / "plain.toml") << "[gait]\ns = 0.30\n";
  const auto speed = run_env("LD_DEBUG=files", "speed plain.toml --json");
  ASSERT_EQ(speed.code, 0) << speed.err;
  EXPECT_EQ(speed.err.find("libpagmo"), std::string::npos);
  EXPECT_EQ(speed.err.find("libpipewalker_pagmo"), std::string::npos);
  EXPECT_NE(speed.err.find("libtbb"), std::string::npos) << "LD_DEBUG=files lists no libraries";
  const auto pareto = run_env("LD_DEBUG=files", "pareto front.toml -o p.h5 -q --set pareto.generations=1");
  ASSERT_EQ(pareto.code, 0) << pareto.err.substr(pareto.err.size() > 4000 ? pareto.err.size() - 4000 : 0);
  EXPECT_NE(pareto.err.find("libpipewalker_pagmo.so"), std::string::npos);
  EXPECT_NE(pareto.err.find("libpagmo"), std::string::npos);
}

// A module that is not there, or not a module, fails `pareto` with the path and the reason
// (exit 1, no output), and nothing else.
TEST_F(ParetoCli, AMissingOrDamagedPagmoModuleIsAClearError) {
  const std::string missing = (dir_ / "none" / "libpipewalker_pagmo.so").string();
  const auto r = run_env("PIPEWALKER_PAGMO_MODULE='" + missing + "'", "pareto front.toml -o m.h5 -q");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot find the pagmo2 module"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("PIPEWALKER_PAGMO_MODULE"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.h5"));
  std::ofstream(dir_ / "bad.so") << "not a shared library\n";
  const auto bad = run_env("PIPEWALKER_PAGMO_MODULE='" + (dir_ / "bad.so").string() + "'", "pareto front.toml -o m.h5 -q");
  EXPECT_EQ(bad.code, 1) << bad.err;
  EXPECT_NE(bad.err.find("cannot load the pagmo2 module"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("bad.so"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir_ / "m.h5"));
  // the other commands do not need it
  std::ofstream(dir_ / "plain.toml") << "";
  EXPECT_EQ(run_env("PIPEWALKER_PAGMO_MODULE='" + missing + "'", "speed plain.toml").code, 0);
}

}  // namespace
