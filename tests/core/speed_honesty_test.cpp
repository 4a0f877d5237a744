// Answers that must not mislead (issue 13): V below dv, overflow-sized inputs, solver settings
// that cannot resolve the gait, minmax certified by fine scans (the scan's stop flag:
// speed_scan_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "core/build_info.hpp"
#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"

namespace pw {
namespace {

Design with_gait(double s, double x2) {
  Design d;
  d.s = s;
  d.x2 = {x2, x2, x2, x2};
  return d;
}

void scale_drives(Design& d, double x) {
  for (DriveLimits* dl : {&d.hip, &d.knee}) dl->max_speed = dl->current_torque = dl->braking_torque = dl->stall_torque = x;
}

TEST(SpeedHonesty, DvAboveVExactIsBelowDvWithVExactReported) {
  Design d;
  d.solver.dv = 1.0;
  SpeedWorkspace ws;
  const SpeedResult r = max_speed_exact(make_model(d), ws);
  EXPECT_EQ(r.status, SpeedStatus::BelowDv);
  EXPECT_EQ(r.V, 0.0);
  EXPECT_NEAR(r.V_exact, 0.0791560887, 1e-9);
  EXPECT_EQ(word(r.status), "below_dv");
  // The scan says the same: no multiple of dv is admissible.
  d.solver.mode = SpeedMode::Scan;
  d.solver.dv = 0.1;
  EXPECT_EQ(max_speed(make_model(d)).status, SpeedStatus::BelowDv);
}

TEST(SpeedHonesty, StatusWordsRoundTripFromOneTable) {
  ASSERT_EQ(words<SpeedStatus>().size(), 5u);
  for (std::size_t i = 0; i < words<SpeedStatus>().size(); ++i) {
    const auto s = from_word<SpeedStatus>(words<SpeedStatus>()[i]);
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(int(*s), int(i));
    EXPECT_EQ(word(*s), words<SpeedStatus>()[i]);
  }
  EXPECT_FALSE(from_word<SpeedStatus>("bogus").has_value());
}

// Huge drive limits: V grows as their square root (inertia dominates); never wrong by orders
// of magnitude (before: 4e39 instead of 1.4e49 at 1e100).
TEST(SpeedHonesty, HugeDriveLimitsGiveTheScalingLawNotRoundOff) {
  SpeedWorkspace ws;
  auto V_at = [&](double x) {
    Design d;
    scale_drives(d, x);
    d.solver.v_max = 1e100;
    return max_speed_exact(make_model(d), ws, {.margins = false});
  };
  const SpeedResult r100 = V_at(1e100), r98 = V_at(1e98), r40 = V_at(1e40);
  ASSERT_EQ(r100.status, SpeedStatus::Feasible);
  EXPECT_NEAR(r100.V_exact / r98.V_exact, 10.0, 1e-9);
  EXPECT_NEAR(r100.V_exact / r40.V_exact, 1e30, 1e30 * 1e-9);
  EXPECT_NEAR(r100.V_exact, 1.4361e49, 0.0001e49);
  // Beyond 1e100 a value is refused, naming the rule.
  const ParameterSpec* p = find_parameter("drives.hip.stall_torque");
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(check_value(*p, 1e150).has_value());
  EXPECT_FALSE(check_value(*p, 1e100).has_value());
}

TEST(SpeedHonesty, SolverSettingsThatCannotResolveTheGaitAreRefused) {
  Design d;
  EXPECT_EQ(min_samples(d), 40);  // tau1 = 0.025: one sample per safety interval
  EXPECT_FALSE(check_solver_settings(d).has_value());
  d.solver.samples = 39;
  auto p = check_solver_settings(d);
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->key, "solver.samples");
  d.tau_ratio = 0.0;  // no safety interval: still at least 20
  d.solver.samples = 19;
  EXPECT_TRUE(check_solver_settings(d).has_value());
  d.solver.samples = 20;
  EXPECT_FALSE(check_solver_settings(d).has_value());
  // Scan mode: at most 1e6 velocity steps, naming both keys.
  Design s;
  s.solver.mode = SpeedMode::Scan;
  s.solver.dv = 1e-9;
  p = check_solver_settings(s);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(p->key.find("solver.v_max"), std::string::npos);
  EXPECT_NE(p->key.find("solver.dv"), std::string::npos);
  s.solver.dv = 1e-5;
  EXPECT_FALSE(check_solver_settings(s).has_value());
}

// The samples = 1 answer (0.244 m/s) is far from the converged 0.079: the reason the settings
// check exists. Doubling the samples keeps the old ones, so V_exact can only fall; it settles
// within 0.2 % of the continuous limit by the paper's T/100.
TEST(SpeedHonesty, VExactConvergesWithSamples) {
  SpeedWorkspace ws;
  auto V_exact = [&](int N) {
    Design d;
    d.solver.samples = N;
    return max_speed_exact(make_model(d), ws, {.margins = false}).V_exact;
  };
  const double limit = V_exact(25600);
  double prev = V_exact(100);
  EXPECT_NEAR(prev, limit, 2e-3 * limit);
  for (int N : {200, 400, 800, 1600, 3200, 6400, 12800}) {
    const double v = V_exact(N);
    EXPECT_LE(v, prev) << N;
    EXPECT_GE(v, limit) << N;
    prev = v;
  }
  EXPECT_NEAR(limit, 0.0790237, 1e-6);
  EXPECT_GT(V_exact(1), 0.2);  // what the check refuses
}

// kappa "minmax" in closed form keeps V exact: a fine scan of the time-domain simulation below
// V_exact finds no violation, and one just above it does.
TEST(SpeedHonesty, MinMaxVExactCertifiedByAFineScan) {
  SpeedWorkspace ws;
  int checked = 0;
  for (int i = 0; i < 10; i += 3)
    for (int j = 0; j < 10; j += 2) {
      Design d = with_gait(0.01 + 0.05 * i, 0.14 - 0.03 * j);
      d.solver.kappa = KappaRule::MinMax;
      d.inclination = 0.3 * (j % 3);
      d.roll = 0.2 * (i % 2);
      const Model m = make_model(d);
      const SpeedResult r = max_speed_exact(m, ws, {.margins = false});
      if (r.status != SpeedStatus::Feasible) continue;
      ++checked;
      for (int k = 1; k <= 400; ++k) {
        const double v = r.V_exact * k / 400.0 * (1.0 - 1e-9);
        ASSERT_TRUE(check_limits(m, simulate_step(m, v)).ok) << "s " << d.s << " x2 " << d.x2[0] << " k " << k;
      }
      EXPECT_FALSE(check_limits(m, simulate_step(m, r.V_exact * (1.0 + 1e-7))).ok) << "s " << d.s << " x2 " << d.x2[0];
    }
  EXPECT_GE(checked, 6);
}

TEST(SpeedHonesty, BuildInstructionSetIsNamed) {
  const std::string_view s = build_instruction_set();
  EXPECT_FALSE(s.empty());
  EXPECT_EQ(s.find("unknown"), std::string_view::npos);
}

}  // namespace
}  // namespace pw
