// V(design): the exact mode against the paper's scan, the binding limit, and edge cases.
#include "core/speed_limit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/gait.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"

namespace pw {
namespace {

Design gait(double l2, double s, double x2) {
  Design d;
  d.l2 = l2;
  d.s = s;
  d.x2 = {x2, x2, x2, x2};
  return d;
}

double drive_limits_scale_speed(const Design& d, int joint) { return (joint == 0 ? d.hip : d.knee).max_speed; }
double drive_limits_scale_torque(const Design& d, int joint) { return (joint == 0 ? d.hip : d.knee).stall_torque; }

SpeedResult run(Design d, SpeedMode mode) {
  d.solver.mode = mode;
  return max_speed(make_model(d));
}

using testing::random_design;

TEST(SpeedLimit, ExactEqualsScanOnEveryFeasibleCellOfTables1To3) {
  std::vector<Design> designs;
  for (double roll : {0.0, M_PI / 4})
    for (double inc : {-M_PI / 2, -M_PI / 4, 0.0, M_PI / 4, M_PI / 2}) {
      Design d = gait(0.15, 0.30, 0.08);
      d.roll = roll;
      d.inclination = inc;
      designs.push_back(d);
    }
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) designs.push_back(gait(0.15, 0.01 + 0.05 * i, 0.14 - 0.03 * j));
  for (int l = 0; l < 7; ++l)
    for (int i = 1; i <= 8; ++i)
      for (int j = -7; j <= 7; ++j) designs.push_back(gait(0.13 + 0.02 * l, 0.06 * i, 0.03 * j));
  int feasible = 0;
  for (const Design& d : designs) {
    const SpeedResult e = run(d, SpeedMode::Exact);
    if (e.status == SpeedStatus::Infeasible) continue;
    ++feasible;
    const SpeedResult s = run(d, SpeedMode::Scan);
    EXPECT_EQ(e.V, s.V) << "l2 " << d.l2 << " s " << d.s << " x2 " << d.x2[0] << " V_exact " << e.V_exact;
  }
  EXPECT_GT(feasible, 300);
}

// Exact and scan agree on random designs; any disagreement must be a violation window narrower
// than dv that the scan stepped over, which a fine scan then finds.
TEST(SpeedLimit, ExactEqualsScanOn1000RandomDesigns) {
  std::mt19937 rng(20261213);
  int minmax = 0, at_rest = 0, stepped_over = 0;
  for (int k = 0; k < 1000; ++k) {
    Design d = random_design(rng);
    const SpeedResult e0 = run(d, SpeedMode::Exact);
    ASSERT_NE(e0.status, SpeedStatus::Infeasible) << e0.condition;
    // A dv that keeps the scan to at most ~150 trials (the exact mode rounds to any dv).
    d.solver.dv = std::max(0.001, std::ceil(e0.V_exact / 150 * 1000) / 1000);
    const SpeedResult e = run(d, SpeedMode::Exact);
    const SpeedResult s = run(d, SpeedMode::Scan);
    minmax += d.solver.kappa == KappaRule::MinMax;
    at_rest += e.status == SpeedStatus::AtRest;
    if (e.V != s.V) {
      // The scan can only be above: it stepped over a narrow window. Prove it with a fine scan.
      ASSERT_GT(s.V, e.V) << "design " << k;
      Design fine = d;
      fine.solver.dv = d.solver.dv / 1000;
      fine.solver.mode = SpeedMode::Scan;
      const SpeedResult f = max_speed(make_model(fine));
      EXPECT_NEAR(f.V, e.V_exact, 2 * fine.solver.dv) << "design " << k;
      ++stepped_over;
      continue;
    }
  }
  EXPECT_GT(minmax, 150);
  EXPECT_LT(at_rest, 250);
  // Recorded: the number of designs whose violation window is narrower than dv.
  EXPECT_LE(stepped_over, 5);
  RecordProperty("stepped_over", stepped_over);
  RecordProperty("at_rest", at_rest);
}

TEST(SpeedLimit, BindingLimitHasZeroSlackAndLimitsHoldJustBelowAndBreakJustAbove) {
  std::mt19937 rng(5);
  std::vector<Design> designs{gait(0.15, 0.30, 0.08), gait(0.25, 0.12, 0.15), gait(0.15, 0.01, 0.14)};
  for (int k = 0; k < 60; ++k) designs.push_back(random_design(rng));
  for (const Design& d : designs) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    const SpeedResult r = max_speed_exact(m, ws);
    if (r.status != SpeedStatus::Feasible) continue;
    const auto& b = r.binding;
    const double slack = b.condition == LimitCondition::SpeedLimit ? r.speed_margin[b.leg][b.joint]
                                                                    : r.torque_margin[b.leg][b.joint];
    const double scale = b.condition == LimitCondition::SpeedLimit ? drive_limits_scale_speed(d, b.joint)
                                                                    : drive_limits_scale_torque(d, b.joint);
    EXPECT_NEAR(slack, 0.0, 1e-9 * scale) << word(b.condition);
    // Every other joint has non-negative margin at V_exact.
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 2; ++j) {
        EXPECT_GE(r.speed_margin[i][j], -1e-9);
        EXPECT_GE(r.torque_margin[i][j], -1e-9);
      }
    // Independently, in the time domain: all limits hold at 0.999 V_exact (and at lower speeds),
    // and one breaks at 1.001 V_exact.
    for (double f : {0.3, 0.7, 0.999}) EXPECT_TRUE(check_limits(m, simulate_step(m, f * r.V_exact)).ok) << f;
    const LimitsCheck above = check_limits(m, simulate_step(m, 1.001 * r.V_exact));
    EXPECT_FALSE(above.ok);
  }
}

TEST(SpeedLimit, ExampleOneBindsOnTheHipMotorLine) {
  const SpeedResult r = run(gait(0.15, 0.30, 0.08), SpeedMode::Exact);
  EXPECT_EQ(r.status, SpeedStatus::Feasible);
  EXPECT_NEAR(r.V_exact, 0.0791560, 1e-6);
  EXPECT_EQ(r.V, 0.079);
  EXPECT_EQ(r.binding.joint, 0);
  EXPECT_EQ(r.binding.condition, LimitCondition::MotorLine);
  EXPECT_DOUBLE_EQ(r.binding.phase, r.binding.sample / 100.0);
}

TEST(SpeedLimit, InfeasibleAtRestAndCappedDesignsAreReported) {
  Design bad = gait(0.05, 0.30, 0.08);  // l1 + l2 < h
  SpeedResult r = run(bad, SpeedMode::Exact);
  EXPECT_EQ(r.status, SpeedStatus::Infeasible);
  EXPECT_FALSE(r.feasible);
  EXPECT_TRUE(std::isnan(r.V));
  EXPECT_NE(r.condition.find("(3.12)"), std::string::npos);

  Design weak = gait(0.15, 0.30, 0.08);
  weak.hip.current_torque = 1.0;  // cannot hold the robot up even standing still
  for (SpeedMode mode : {SpeedMode::Exact, SpeedMode::Scan}) {
    r = run(weak, mode);
    EXPECT_EQ(r.status, SpeedStatus::AtRest);
    EXPECT_TRUE(r.feasible);
    EXPECT_EQ(r.V, 0.0);
    EXPECT_EQ(r.binding.condition, LimitCondition::CurrentLimit);
  }

  Design capped = gait(0.15, 0.30, 0.08);
  capped.solver.v_max = 0.05;
  for (SpeedMode mode : {SpeedMode::Exact, SpeedMode::Scan}) {
    r = run(capped, mode);
    EXPECT_EQ(r.status, SpeedStatus::Capped);
    EXPECT_NEAR(r.V, 0.05, 1e-12);
  }
}

TEST(SpeedLimit, SymmetricLegsGetEqualAnglesAndDeterministicResults) {
  const Model m = make_model(gait(0.17, 0.24, 0.09));
  const StepTrajectory st = simulate_step(m, 0.05);
  for (int n = 0; n < st.n_samples; ++n)
    for (int i = 0; i < kLegs; i += 2)
      for (int j = 0; j < 2; ++j) EXPECT_EQ(st.q[StepTrajectory::at(n, i, j)], st.q[StepTrajectory::at(n, i + 1, j)]);
  // Same x2 and gamma for all pairs: plane 2 repeats plane 1 half a period later (5.2°).
  const int half = (st.n_samples - 1) / 2;
  for (int n = 0; n + half < st.n_samples; ++n)
    for (int j = 0; j < 2; ++j)
      EXPECT_NEAR(st.q[StepTrajectory::at(n, 0, j)], st.q[StepTrajectory::at(n + half, 4, j)], 1e-12);
  SpeedWorkspace ws;
  const SpeedResult a = max_speed_exact(m, ws), b = max_speed_exact(m, ws);
  EXPECT_EQ(a.V_exact, b.V_exact);
}

}  // namespace
}  // namespace pw
