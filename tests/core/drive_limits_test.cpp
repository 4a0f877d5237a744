// The drive envelope (5.5)-(5.6).
#include "core/drive_limits.hpp"

#include <gtest/gtest.h>

#include "tests/support/paper_robot.hpp"

namespace pw {
namespace {

using pw_test::kHip;

TEST(DriveLimits, PsiHasThePiecesOfFig4) {
  const double wstar = 1.363 * (1 - 43.0 / 276.0);
  EXPECT_DOUBLE_EQ(envelope_psi(kHip, -0.5), 68.0);  // braking
  EXPECT_DOUBLE_EQ(envelope_psi(kHip, 0.0), 43.0);   // current limit
  EXPECT_DOUBLE_EQ(envelope_psi(kHip, 0.9 * wstar), 43.0);
  EXPECT_NEAR(envelope_psi(kHip, wstar), 43.0, 1e-12);  // continuous at w*
  EXPECT_NEAR(envelope_psi(kHip, 1.2), 276.0 * (1 - 1.2 / 1.363), 1e-12);
  EXPECT_NEAR(envelope_psi(kHip, 1.363), 0.0, 1e-12);
}

TEST(DriveLimits, SlackNamesTheBindingPiece) {
  EnvelopeSlack s = envelope_slack(kHip, 0.2, 40.0);
  EXPECT_TRUE(s.ok());
  EXPECT_DOUBLE_EQ(s.torque, 3.0);
  EXPECT_EQ(s.torque_condition, LimitCondition::CurrentLimit);
  s = envelope_slack(kHip, 1.3, 20.0);  // on the motor line: Psi = 276 (1 - 1.3/1.363) = 12.76
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.torque_condition, LimitCondition::MotorLine);
  s = envelope_slack(kHip, 0.5, -70.0);  // moving forward, torque backwards: braking
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.torque_condition, LimitCondition::BrakingLimit);
  EXPECT_DOUBLE_EQ(s.torque, -2.0);
  s = envelope_slack(kHip, -0.5, 60.0);  // braking allows up to 68 against the motion
  EXPECT_TRUE(s.ok());
  s = envelope_slack(kHip, -0.5, -60.0);  // driving backwards: current limit 43
  EXPECT_EQ(s.torque_condition, LimitCondition::CurrentLimit);
  EXPECT_FALSE(s.ok());
  s = envelope_slack(kHip, 1.4, 0.0);
  EXPECT_LT(s.speed, 0.0);
  EXPECT_EQ(word(LimitCondition::MotorLine), "motor_line");
}

}  // namespace
}  // namespace pw
