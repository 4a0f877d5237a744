// The gait of section 3: foot law continuity, periodicity, derivatives, phase vs time forms,
// and the gait constraints (5.7), (5.8), (3.12), (3.14).
#include "core/gait.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace pw {
namespace {

Model example1() { return make_model(Design{}); }

TEST(Gait, LegPhaseShiftsPlaneTwoByHalfAPeriodAndWraps) {
  EXPECT_DOUBLE_EQ(leg_phase(0, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(leg_phase(1, 0.3), 0.3);
  EXPECT_DOUBLE_EQ(leg_phase(2, 0.3), 0.8);
  EXPECT_DOUBLE_EQ(leg_phase(3, 0.75), 0.25);
  EXPECT_DOUBLE_EQ(leg_phase(0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(leg_phase(2, 0.5), 0.0);
}

TEST(Gait, FootLawIsContinuousAndPeriodic) {
  Design d;
  d.x2 = {0.08, 0.05, 0.02, -0.01};
  const Model m = make_model(d);
  for (int k = 0; k < kPairs; ++k) {
    const FootState a = foot_law_phase(m, k, 0.0), b = foot_law_phase(m, k, 1.0 - 1e-12);
    EXPECT_NEAR(a.x, b.x, 1e-9);
    EXPECT_NEAR(a.y, b.y, 1e-9);
    EXPECT_NEAR(a.dx, b.dx, 1e-9);
    EXPECT_DOUBLE_EQ(a.x, d.x2[k]);  // touchdown at x2
    // Continuity of x, y and the first derivatives at every piece boundary.
    const double tau = m.tau1;
    for (double ph : {0.5, 0.5 + tau, 0.75, 1.0 - tau}) {
      const FootState l = foot_law_phase(m, k, ph - 1e-10), r = foot_law_phase(m, k, ph + 1e-10);
      EXPECT_NEAR(l.x, r.x, 1e-9) << ph;
      EXPECT_NEAR(l.y, r.y, 1e-9) << ph;
      EXPECT_NEAR(l.dx, r.dx, 1e-7) << ph;
      EXPECT_NEAR(l.dy, r.dy, 1e-7) << ph;
    }
    // The swing carries the foot s forward relative to the pipe: lift-off x1 = x2 - s/2 (3.6).
    EXPECT_NEAR(foot_law_phase(m, k, 0.5).x, d.x2[k] - d.s / 2, 1e-15);
    // Highest point Delta above the wall at mid-swing (3.11).
    EXPECT_NEAR(foot_law_phase(m, k, 0.75).y, -m.h + m.lift, 1e-15);
  }
}

TEST(Gait, AnalyticDerivativesMatchFiniteDifferences) {
  const Model m = example1();
  const double h = 1e-6;
  for (double ph = 0.003; ph < 1.0; ph += 0.0137) {
    const FootState a = foot_law_phase(m, 0, ph - h), c = foot_law_phase(m, 0, ph + h), b = foot_law_phase(m, 0, ph);
    if (std::abs(ph - 0.75) < 2 * h) continue;
    EXPECT_NEAR(b.dx, (c.x - a.x) / (2 * h), 1e-6) << ph;
    EXPECT_NEAR(b.dy, (c.y - a.y) / (2 * h), 1e-6) << ph;
    EXPECT_NEAR(b.ddx, (c.dx - a.dx) / (2 * h), 1e-4) << ph;
    EXPECT_NEAR(b.ddy, (c.dy - a.dy) / (2 * h), 1e-4) << ph;
  }
}

TEST(Gait, TimeFormEqualsPhaseFormUnderTheScalingLaw) {
  // docs/MODEL.md#exact-v-the-scaling-law: x(t) = X(t/T), x' = X'/T, x'' = X''/T^2 with tau = tau1 T.
  const Model m = example1();
  for (double v : {0.01, 0.079, 0.3}) {
    const double T = m.design.s / v;
    for (double ph = 0.0; ph < 1.0; ph += 0.01) {
      const FootState p = foot_law_phase(m, 1, ph), t = foot_law_time(m, 1, ph * T, v);
      EXPECT_EQ(p.supporting, t.supporting);
      EXPECT_NEAR(t.x, p.x, 1e-12);
      EXPECT_NEAR(t.y, p.y, 1e-12);
      EXPECT_NEAR(t.dx, p.dx / T, 1e-11);
      EXPECT_NEAR(t.dy, p.dy / T, 1e-11);
      EXPECT_NEAR(t.ddx, p.ddx / (T * T), 1e-10);
      EXPECT_NEAR(t.ddy, p.ddy / (T * T), 1e-10);
    }
  }
}

TEST(Gait, ConstraintsOf57And58) {
  const Model m = example1();
  const GaitBounds b = gait_bounds(m);
  EXPECT_NEAR(b.reach, std::sqrt(0.3 * 0.3 - 0.2625 * 0.2625), 1e-15);
  EXPECT_TRUE(check_gait(m).feasible);
  Design d;
  d.s = 0.06;
  d.x2 = {-0.13, -0.13, -0.13, -0.13};  // a "-" cell of Table 2
  GaitCheck c = check_gait(make_model(d));
  EXPECT_FALSE(c.feasible);
  EXPECT_NE(c.condition.find("(5.7)"), std::string::npos);
  d.x2 = {-0.10, -0.10, -0.10, -0.10};
  EXPECT_TRUE(check_gait(make_model(d)).feasible);
  d.s = 0.9;
  EXPECT_NE(check_gait(make_model(d)).condition.find("(5.8)"), std::string::npos);
  Design e;
  e.l2 = 0.05;  // l1 + l2 < h
  EXPECT_NE(check_gait(make_model(e)).condition.find("(3.12)"), std::string::npos);
  Design f;
  f.l2 = 0.27;  // longer than h
  EXPECT_NE(check_gait(make_model(f)).condition.find("(3.14)"), std::string::npos);
  // One pair out of bounds is enough.
  Design g;
  g.x2[3] = 0.2;
  c = check_gait(make_model(g));
  EXPECT_FALSE(c.feasible);
  EXPECT_NE(c.condition.find("(7,8)"), std::string::npos);
}

TEST(Gait, DerivedValuesFollowL2) {
  Design d;
  d.l2 = 0.21;
  const Model m = make_model(d);
  EXPECT_DOUBLE_EQ(m.h, 0.375 - 0.1125);
  EXPECT_DOUBLE_EQ(m.a2, 0.105);
  EXPECT_DOUBLE_EQ(m.b2, 0.0);
  EXPECT_DOUBLE_EQ(m.I2, 0.21 * 0.21 / 3.0);
  EXPECT_DOUBLE_EQ(m.lift, 0.5 * (m.h - 0.21));
  d.lift_rule = LiftRule::HalfMaxClearance;
  EXPECT_DOUBLE_EQ(make_model(d).lift, 0.5 * (m.h - 0.15));
  d.a2 = 0.1;
  d.I2 = 0.02;
  EXPECT_DOUBLE_EQ(make_model(d).a2, 0.1);
  EXPECT_DOUBLE_EQ(make_model(d).I2, 0.02);
}

}  // namespace
}  // namespace pw

namespace pw {
namespace {

TEST(Gait, UnexplainedCheckAgreesWithTheExplainedOne) {
  int infeasible = 0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j)
      for (int l = 0; l < 8; ++l) {
        Design d;
        d.s = 0.02 + 0.05 * i;
        d.x2 = {0.2 - 0.035 * j, 0.2 - 0.035 * j, 0.1, 0.2 - 0.035 * j};
        d.l2 = 0.08 + 0.03 * l;  // through (3.12) and (3.14)
        const Model m = make_model(d);
        const GaitCheck a = check_gait(m, true), b = check_gait(m, false);
        EXPECT_EQ(a.feasible, b.feasible) << a.condition;
        EXPECT_TRUE(b.condition.empty());
        infeasible += !a.feasible;
      }
  EXPECT_GT(infeasible, 100);
  EXPECT_LT(infeasible, 12 * 12 * 8);
}

}  // namespace
}  // namespace pw
