// How much of the drive envelope (5.5)-(5.6) a joint uses: 1 exactly where envelope_slack is 0.
#include "core/limit_use.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/speed_limit.hpp"

#include "tests/support/paper_robot.hpp"

namespace pw {
namespace {

using pw_test::kHip;

TEST(LimitUse, OneOnTheBoundaryOfEveryPiece) {
  const double ws = 1.363 * (1 - 43.0 / 276.0);
  EXPECT_DOUBLE_EQ(limit_use(kHip, 0.2, 43.0).use, 1.0);
  EXPECT_EQ(limit_use(kHip, 0.2, 43.0).condition, LimitCondition::CurrentLimit);
  EXPECT_DOUBLE_EQ(limit_use(kHip, -0.2, 68.0).use, 1.0);
  EXPECT_EQ(limit_use(kHip, -0.2, 68.0).condition, LimitCondition::BrakingLimit);
  EXPECT_EQ(limit_use(kHip, 0.2, -68.0).condition, LimitCondition::BrakingLimit);  // against the motion
  const double w = 0.5 * (ws + 1.363);
  EXPECT_NEAR(limit_use(kHip, w, envelope_psi(kHip, w)).use, 1.0, 1e-12);
  EXPECT_EQ(limit_use(kHip, w, envelope_psi(kHip, w)).condition, LimitCondition::MotorLine);
  EXPECT_EQ(limit_use(kHip, 1.4, -1.0).condition, LimitCondition::SpeedLimit);
  EXPECT_DOUBLE_EQ(limit_use(kHip, 1.4, -1.0).use, 1.4 / 1.363);
  // inside <=> use < 1, on a grid of the plane
  for (double qd = -1.5; qd <= 1.5; qd += 0.05)
    for (double M = -80; M <= 80; M += 1.7) {
      const EnvelopeSlack s = envelope_slack(kHip, qd, M);
      const LimitUse u = limit_use(kHip, qd, M);
      if (std::abs(s.speed) > 1e-9 && std::abs(s.torque) > 1e-9) {
        EXPECT_EQ(s.ok(), u.use < 1.0) << qd << " " << M;
      }
    }
}

TEST(LimitUse, PolygonCorners) {
  const auto p = envelope_polygon(kHip);
  ASSERT_EQ(p.size(), 11u);
  EXPECT_EQ(p.front(), p.back());
  for (const auto& c : p) {  // (0, +-Mb): where Psi jumps from Mc to Mb, the braking side's corner
    if (c[0] != 0.0) {
      EXPECT_NEAR(limit_use(kHip, c[0], c[1]).use, 1.0, 1e-12) << c[0] << " " << c[1];
    }
  }
  EXPECT_DOUBLE_EQ(limit_use(kHip, -1e-12, 68.0).use, 1.0);
}

TEST(LimitUse, ClosestLimitAtVIsTheBindingLimit) {
  const Model m = make_model(paper_design());
  const SpeedResult r = max_speed(m);
  const StepTrajectory st = simulate_step(m, r.V);
  const ClosestLimit c = closest_limit(m, st);
  EXPECT_EQ(c.leg, r.binding.leg);
  EXPECT_EQ(c.joint, r.binding.joint);
  EXPECT_EQ(c.at.condition, r.binding.condition);
  EXPECT_LE(c.at.use, 1.0);
  EXPECT_GT(c.at.use, 0.99);
  EXPECT_NEAR(double(c.sample) / m.design.solver.samples, r.binding.phase, 0.011);
  // restricted to one joint: that joint's samples only
  const ClosestLimit k = closest_limit(m, st, 4, 1);
  EXPECT_EQ(k.leg, 4);
  EXPECT_EQ(k.joint, 1);
  EXPECT_LT(k.at.use, c.at.use);
}

}  // namespace
}  // namespace pw
