// V by the paper's scan (core/speed_scan.cpp): V = v_(K-1) with v_K the first decimal k dv whose
// step breaks a limit; the margins are those of the step simulated at V; at rest, capped and below
// dv are named; the stop flag ends a scan inside a design.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "core/speed_limit.hpp"
#include "core/speed_steps.hpp"
#include "core/step.hpp"

namespace pw {
namespace {

Design scan_design(double s, double x2) {
  Design d;
  d.s = s;
  d.x2 = {x2, x2, x2, x2};
  d.solver.mode = SpeedMode::Scan;
  return d;
}

TEST(SpeedScan, VIsTheLastDecimalSpeedBeforeTheFirstBreak) {
  for (double dv : {0.001, 0.003}) {
    Design d = scan_design(0.30, 0.08);
    d.solver.dv = dv;
    const Model m = make_model(d);
    const SpeedResult r = max_speed_scan(m);
    ASSERT_EQ(r.status, SpeedStatus::Feasible);
    const DecimalStep step = decimal_step(dv);
    const double K = std::nearbyint(r.V / dv) + 1.0;
    EXPECT_EQ(r.V, step_multiple(step, K - 1.0));
    EXPECT_EQ(r.trials, int(K));
    for (double k = 1.0; k < K; k += 1.0) EXPECT_TRUE(check_limits(m, simulate_step(m, step_multiple(step, k))).ok) << k;
    const LimitsCheck broken = check_limits(m, simulate_step(m, step_multiple(step, K)));
    ASSERT_FALSE(broken.ok);
    EXPECT_EQ(r.binding.leg, broken.leg);
    EXPECT_EQ(r.binding.joint, broken.joint);
    EXPECT_EQ(int(r.binding.condition), broken.condition);
    EXPECT_EQ(r.binding.sample, broken.sample);
    // The margins: the smallest slacks of the step at V.
    const StepTrajectory at_V = simulate_step(m, r.V);
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 2; ++j) {
        double speed = INFINITY, torque = INFINITY;
        for (int n = 0; n < at_V.n_samples; ++n) {
          const std::size_t idx = StepTrajectory::at(n, i, j);
          const EnvelopeSlack s = envelope_slack(j == 0 ? d.hip : d.knee, at_V.qdot[idx], at_V.torque[idx]);
          speed = std::min(speed, s.speed);
          torque = std::min(torque, s.torque);
        }
        EXPECT_EQ(r.speed_margin[i][j], speed);
        EXPECT_EQ(r.torque_margin[i][j], torque);
      }
  }
}

TEST(SpeedScan, AtRestCappedAndBelowDvAreNamed) {
  Design weak = scan_design(0.30, 0.08);
  weak.hip.current_torque = 1.0;
  SpeedResult r = max_speed_scan(make_model(weak));
  EXPECT_EQ(r.status, SpeedStatus::AtRest);
  EXPECT_EQ(r.V, 0.0);
  EXPECT_TRUE(std::isnan(r.V_exact));
  Design capped = scan_design(0.30, 0.08);
  capped.solver.v_max = 0.0505;
  r = max_speed_scan(make_model(capped));
  EXPECT_EQ(r.status, SpeedStatus::Capped);
  EXPECT_EQ(r.V, 0.05);
  EXPECT_EQ(r.trials, 51);
  Design coarse = scan_design(0.30, 0.08);
  coarse.solver.dv = 0.1;
  r = max_speed_scan(make_model(coarse));
  EXPECT_EQ(r.status, SpeedStatus::BelowDv);
  EXPECT_EQ(r.V, 0.0);
  Design bad = scan_design(0.30, 0.08);
  bad.l2 = 0.05;  // l1 + l2 < h
  r = max_speed_scan(make_model(bad));
  EXPECT_EQ(r.status, SpeedStatus::Infeasible);
  EXPECT_NE(r.condition.find("(3.12)"), std::string::npos);
}

TEST(SpeedScan, AStopFlagAlreadySetStopsBeforeTheFirstStep) {
  std::atomic<bool> stop{true};
  const SpeedResult r = max_speed_scan(make_model(scan_design(0.30, 0.08)), {.stop = &stop});
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(std::isnan(r.V));
  EXPECT_EQ(r.trials, 0);
}

TEST(SpeedScan, StopsInsideADesignWhenTheStopFlagIsSet) {
  Design d;
  d.solver.mode = SpeedMode::Scan;
  d.solver.dv = 1e-7;  // ~8e5 steps: minutes without the flag
  std::atomic<bool> stop{false};
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  const auto t0 = std::chrono::steady_clock::now();
  const SpeedResult r = max_speed_scan(make_model(d), {.stop = &stop});
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  setter.join();
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(std::isnan(r.V));
  EXPECT_LT(s, 5.0);
  EXPECT_GT(r.trials, 0);
}

}  // namespace
}  // namespace pw
