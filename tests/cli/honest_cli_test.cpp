// The executable refuses what would mislead, with exit 2 and the key at fault (issue 13).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/cli_support.hpp"

namespace {

const std::string kExample1 = PIPEWALKER_SOURCE_DIR "/configs/paper/example1.toml";

class HonestCli : public pw_test::ScratchTest {
 protected:
  HonestCli() : ScratchTest("pw_honest_") {}
  pw_test::CliResult run(const std::string& args) const { return pw_test::run_pipewalker(dir_, args); }
};

TEST_F(HonestCli, TooFewSamplesAreRefusedWithTheReason) {
  const auto r = run("speed '" + kExample1 + "' --set solver.samples=1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("solver.samples"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("safety interval"), std::string::npos) << r.err;
  EXPECT_EQ(run("speed '" + kExample1 + "' --set solver.samples=40").code, 0);
}

TEST_F(HonestCli, ScanWithTooManyVelocityStepsIsRefusedNamingBothKeys) {
  const auto r = run("speed '" + kExample1 + "' --set solver.dv=1e-9 --set 'solver.mode=\"scan\"'");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("solver.v_max"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("solver.dv"), std::string::npos) << r.err;
}

TEST_F(HonestCli, DvAboveVExactReportsBelowDv) {
  const auto r = run("speed '" + kExample1 + "' --set solver.dv=1 --json");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("\"below_dv\""), std::string::npos) << r.out;
  EXPECT_NEAR(pw_test::json_value(r.out, "V_exact"), 0.0791561, 1e-6) << r.out;
}

TEST_F(HonestCli, OverflowSizedDriveLimitsAreRefusedNamingTheKey) {
  std::string sets;
  for (const char* j : {"hip", "knee"})
    for (const char* f : {"max_speed", "current_torque", "braking_torque", "stall_torque"})
      sets += std::string(" --set drives.") + j + "." + f + "=1e150";
  const auto r = run("speed '" + kExample1 + "'" + sets);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("drives.hip.max_speed"), std::string::npos) << r.err;
}

TEST_F(HonestCli, SimulateRefusesSpeedsAboveVMaxOrNotPositive) {
  const std::string out = (dir_ / "step.h5").string();
  for (const char* v : {"1e300", "11", "0", "-1", "nan", "inf"}) {
    const auto r = run("simulate '" + kExample1 + "' --speed " + v + " -o '" + out + "'");
    EXPECT_EQ(r.code, 2) << v << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << v;
  }
  EXPECT_EQ(run("simulate '" + kExample1 + "' --speed 0.05 -o '" + out + "'").code, 0);
}

}  // namespace
