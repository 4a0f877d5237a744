// Leg kinematics (1.4)-(1.6): round trips on both knee branches, reach, rates against finite
// differences.
#include "core/kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pw {
namespace {

const LegLengths kLeg{0.15, 0.19};

TEST(Kinematics, InverseThenForwardReturnsTheFootOnBothBranches) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(-0.3, 0.3), uy(-0.33, -0.05);
  int tested = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x = ux(rng), y = uy(rng);
    if (!reachable(kLeg, x, y)) {
      EXPECT_FALSE(inverse_kinematics(kLeg, x, y, 1).has_value());
      continue;
    }
    for (int gamma : {1, -1}) {
      const auto t = inverse_kinematics(kLeg, x, y, gamma);
      ASSERT_TRUE(t.has_value());
      double q1, q2;
      angles_of(*t, q1, q2);
      const FootXY f = forward_kinematics(kLeg, q1, q2);
      EXPECT_NEAR(f.x, x, 1e-13);
      EXPECT_NEAR(f.y, y, 1e-13);
      // gamma is the sign of sin q2 (1.5): the two branches mirror about the hip-foot line.
      EXPECT_GE(gamma * t->s2, 0.0);
      EXPECT_NEAR(t->s1 * t->s1 + t->c1 * t->c1, 1.0, 1e-12);
      EXPECT_NEAR(t->sp, std::sin(q1 - q2), 1e-12);
      ++tested;
    }
  }
  EXPECT_GT(tested, 1000);
}

TEST(Kinematics, ForwardThenInverseRecoversTheAngles) {
  for (double q1 : {-0.9, -0.2, 0.3, 1.1})
    for (double q2 : {-1.2, -0.4, 0.5, 1.3}) {
      const FootXY f = forward_kinematics(kLeg, q1, q2);
      const auto t = inverse_kinematics(kLeg, f.x, f.y, q2 > 0 ? 1 : -1);
      ASSERT_TRUE(t);
      double a, b;
      angles_of(*t, a, b);
      EXPECT_NEAR(a, q1, 1e-12);
      EXPECT_NEAR(b, q2, 1e-12);
    }
}

TEST(Kinematics, ReachIsTheAnnulusOf16) {
  EXPECT_TRUE(reachable(kLeg, 0.0, -(kLeg.l1 + kLeg.l2)));
  EXPECT_FALSE(reachable(kLeg, 0.0, -(kLeg.l1 + kLeg.l2) * 1.001));
  EXPECT_FALSE(reachable(kLeg, 0.0, -0.9 * std::abs(kLeg.l1 - kLeg.l2)));
  EXPECT_FALSE(inverse_kinematics(kLeg, 0.5, -0.2, 1).has_value());
  // Fully stretched: A = 0, a single configuration.
  const auto t = inverse_kinematics(kLeg, 0.0, -(kLeg.l1 + kLeg.l2), 1);
  ASSERT_TRUE(t);
  EXPECT_NEAR(t->s2, 0.0, 1e-7);
}

TEST(Kinematics, JointRatesMatchFiniteDifferencesOfInverseKinematics) {
  // A foot path p(s) = p0 + p1 s + p2 s^2 / 2; q(s) by (1.5); compare with joint_rates.
  const double x0 = 0.05, y0 = -0.24, vx = -0.3, vy = 0.1, ax = 0.7, ay = -0.4;
  for (int gamma : {1, -1}) {
    auto q_at = [&](double s, double& q1, double& q2) {
      const auto t = inverse_kinematics(kLeg, x0 + vx * s + 0.5 * ax * s * s, y0 + vy * s + 0.5 * ay * s * s, gamma);
      angles_of(*t, q1, q2);
    };
    const double h = 1e-4;
    double a1, a2, b1, b2, c1, c2;
    q_at(-h, a1, a2);
    q_at(0, b1, b2);
    q_at(h, c1, c2);
    const auto t0 = inverse_kinematics(kLeg, x0, y0, gamma);
    const JointRates r = joint_rates(kLeg, *t0, vx, vy, ax, ay);
    EXPECT_NEAR(r.dq1, (c1 - a1) / (2 * h), 1e-6);
    EXPECT_NEAR(r.dq2, (c2 - a2) / (2 * h), 1e-6);
    EXPECT_NEAR(r.ddq1, (c1 - 2 * b1 + a1) / (h * h), 1e-4);
    EXPECT_NEAR(r.ddq2, (c2 - 2 * b2 + a2) / (h * h), 1e-4);
  }
}

}  // namespace
}  // namespace pw
