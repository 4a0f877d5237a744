// Legs in the body frame (1.1), (1.2), (1.4): hips, knees and feet of a simulated step.
#include "core/body_frame.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/step.hpp"

namespace pw {
namespace {

double norm(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

TEST(BodyFrame, HipsAtTheirPlaces) {
  const Model m = make_model(paper_design());
  for (int i = 0; i < kLegs; ++i) {
    const Vec3 a = hip_position(m, i);
    EXPECT_DOUBLE_EQ(a[0], (i == 0 || i == 1 || i == 4 || i == 5) ? 0.4 : -0.4) << i;
    EXPECT_DOUBLE_EQ(std::hypot(a[1], a[2]), m.design.d) << i;
    EXPECT_EQ(i < 4 ? a[2] : a[1], 0.0) << i;  // legs 1-4 in plane pi1 (xy), 5-8 in pi2 (xz)
  }
  // Each G_i is a rotation (orthogonal, det +1).
  for (int i = 0; i < kLegs; ++i) {
    const Rotation& G = leg_rotation(i);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        double dot = 0;
        for (int k = 0; k < 3; ++k) dot += G[r][k] * G[c][k];
        EXPECT_DOUBLE_EQ(dot, r == c ? 1.0 : 0.0);
      }
    const double det = G[0][0] * (G[1][1] * G[2][2] - G[1][2] * G[2][1]) -
                       G[0][1] * (G[1][0] * G[2][2] - G[1][2] * G[2][0]) +
                       G[0][2] * (G[1][0] * G[2][1] - G[1][1] * G[2][0]);
    EXPECT_DOUBLE_EQ(det, 1.0) << i;
  }
}

TEST(BodyFrame, SupportingFeetStandOnTheWall) {
  const Model m = make_model(paper_design());
  const StepTrajectory st = simulate_step(m, 0.079);
  ASSERT_TRUE(st.ok);
  int on_wall = 0;
  for (int n = 0; n < st.n_samples; ++n)
    for (int i = 0; i < kLegs; ++i) {
      const LegPoints p = leg_points(m, i, st.q[st.at(n, i, 0)], st.q[st.at(n, i, 1)]);
      EXPECT_NEAR(norm(p.hip, p.knee), m.design.l1, 1e-12);
      EXPECT_NEAR(norm(p.knee, p.foot), m.design.l2, 1e-12);
      // the foot of (1.4) is the step's foot, moved to S
      const Vec3 f = leg_to_body(m, i, st.foot[st.at(n, i, 0)], st.foot[st.at(n, i, 1)]);
      EXPECT_NEAR(norm(f, p.foot), 0.0, 1e-9);
      const double radial = std::hypot(p.foot[1], p.foot[2]);
      EXPECT_LE(radial, m.design.pipe_radius + 1e-9);
      if (st.supporting[std::size_t(n) * kLegs + std::size_t(i)]) {
        EXPECT_NEAR(radial, m.design.pipe_radius, 1e-9) << "sample " << n << " leg " << i + 1;
        ++on_wall;
      }
    }
  EXPECT_GT(on_wall, st.n_samples * 3);
}

}  // namespace
}  // namespace pw
