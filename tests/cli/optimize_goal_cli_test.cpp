// `pipewalker optimize` with an objective and constraints ([optimize] objective, sense,
// constraints): COBYLA natively and Nelder-Mead through the augmented Lagrangian reach the
// target, the reported design re-evaluated by `speed` with its values set by hand gives the
// reported values, and a target no design reaches is an answer (feasible: false), not a crash.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/cli_support.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kMotor = R"([define]
motor = 1.0
"drives.hip.current_torque" = "43 * define.motor"
"drives.hip.braking_torque" = "68 * define.motor"
"drives.hip.stall_torque" = "276 * define.motor"
"drives.knee.current_torque" = "22 * define.motor"
"drives.knee.braking_torque" = "35 * define.motor"
"drives.knee.stall_torque" = "138 * define.motor"
[optimize]
objective = "define.motor"
sense = "minimize"
constraints = [ { expr = "V_exact", min = 0.2 } ]
variables = [
  { key = "define.motor", lower = 0.2, upper = 2.0 },
  { key = "robot.l2", lower = 0.13, upper = 0.25 },
  { key = "gait.s", lower = 0.02, upper = 0.60 },
  { key = "gait.x2", lower = -0.30, upper = 0.30 },
]
starts = [ [1.0, 0.25, 0.12, 0.15] ]
max_evaluations = 3000
)";

class OptimizeGoalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("pw_goal_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    std::ofstream(dir_ / "motor.toml") << kMotor;
  }
  void TearDown() override { fs::remove_all(dir_); }
  pw_test::CliResult run(const std::string& args) { return pw_test::run_pipewalker(dir_, args, dir_); }
  // `speed` at the point, every value set by hand.
  json speed_at(const json& point) {
    std::string sets;
    for (const auto& [k, v] : point.items()) sets += " --set " + k + "=" + pw_test::g17(v.get<double>());
    const auto r = run("speed motor.toml --json" + sets);
    EXPECT_EQ(r.code, 0) << r.err;
    return json::parse(r.out);
  }
  fs::path dir_;
};

TEST_F(OptimizeGoalCli, SmallestMotorForATargetSpeed) {
  for (const std::string method : {"cobyla", "neldermead"}) {
    const auto r = run("optimize motor.toml -o " + method + ".h5 --json --set 'optimize.method=\"" + method + "\"'");
    ASSERT_EQ(r.code, 0) << r.err;
    const json j = json::parse(r.out);
    EXPECT_TRUE(j["feasible"].get<bool>()) << method;
    EXPECT_EQ(j["objective"]["expr"], "define.motor");
    EXPECT_EQ(j["objective"]["sense"], "minimize");
    const double motor = j["objective"]["value"].get<double>();
    EXPECT_EQ(motor, j["point"]["define.motor"].get<double>());
    // Below the paper's drives (1.0, the start); COBYLA, with the constraint native, far below
    // (Nelder-Mead under the augmented Lagrangian stops at a kink of V_exact's envelope).
    EXPECT_LT(motor, method == "cobyla" ? 0.35 : 0.9) << method;
    const json& c = j["constraints"][0];
    EXPECT_EQ(c["expr"], "V_exact");
    EXPECT_GE(c["value"].get<double>(), 0.2);
    if (method == "cobyla") {
      EXPECT_TRUE(c["active"].get<bool>() || c["value"].get<double>() < 0.2005) << c.dump();
    }
    // speed at the reported values gives the reported outputs, bit for bit.
    const json s = speed_at(j["point"]);
    EXPECT_EQ(s["V_exact"].get<double>(), j["outputs"]["V_exact"].get<double>()) << method;
    EXPECT_EQ(s["V"].get<double>(), j["outputs"]["V"].get<double>()) << method;
  }
}

TEST_F(OptimizeGoalCli, ConstraintOnKeysAlone) {
  std::ofstream(dir_ / "legs.toml") << R"([optimize]
method = "cobyla"
constraints = [ { expr = "robot.l1 + robot.l2", max = 0.36 } ]
variables = [ { key = "robot.l2", lower = 0.13, upper = 0.25 }, { key = "gait.s", lower = 0.02, upper = 0.6 },
              { key = "gait.x2", lower = -0.3, upper = 0.3 } ]
starts = [ [0.2, 0.12, 0.15] ]
)";
  const auto r = run("optimize legs.toml -o legs.h5 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["objective"]["expr"], "V_exact");
  EXPECT_LE(0.15 + j["point"]["robot.l2"].get<double>(), 0.36);
  EXPECT_GT(j["point"]["robot.l2"].get<double>(), 0.2);  // it uses the room it has
}

TEST_F(OptimizeGoalCli, UnreachableTargetIsAnAnswer) {
  const auto r = run("optimize motor.toml -o far.h5 --json --set 'optimize.constraints=[{ expr = \"V_exact\", min = 5.0 }]'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_GT(j["violation"].get<double>(), 4.0);
  EXPECT_GT(j["constraints"][0]["violation"].get<double>(), 4.0);
  EXPECT_TRUE(j["point"].is_object());  // the closest design found
  EXPECT_GT(j["outputs"]["V_exact"].get<double>(), 0.2);
}

TEST_F(OptimizeGoalCli, BadGoalsExit2) {
  for (const std::string& set : {std::string("'optimize.objective=\"V_exakt\"'"), std::string("'optimize.sense=\"up\"'"),
                                 std::string("'optimize.constraints=[{ expr = \"V_exact\", min = 1.0, max = 0.5 }]'")}) {
    const auto r = run("optimize motor.toml -o bad.h5 --set " + set);
    EXPECT_EQ(r.code, 2) << set << "\n" << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "bad.h5"));
  }
}

}  // namespace
