// The exact speed limit's statics (core/sample_statics.cpp): per sample, support_statics of the
// feet and mass moments the pairs read there, bit for bit; D2 the legs' sum of d2(Mx)/dtheta2;
// E0 = hyp(Phi, P sin(delta) / 4); the segments cover the step once, each within one plane and
// with every pair reading its law at n + offset.
#include <gtest/gtest.h>

#include <random>

#include "core/reactions.hpp"
#include "core/speed_stages.hpp"
#include "tests/core/random_design.hpp"

namespace pw::detail {
namespace {

std::vector<Design> statics_designs() {
  std::mt19937 rng(20261220);  // the seed, for a failure's report
  std::vector<Design> out{Design{}};
  for (int k = 0; k < 40; ++k) {
    Design d = testing::random_design(rng);
    d.solver.samples = 40 + 5 * k;  // even and odd
    out.push_back(d);
  }
  return out;
}

TEST(SampleStatics, EverySampleIsSupportStaticsOfWhatThePairsRead) {
  for (const Design& d : statics_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(m, ws, true).has_value());
    const SpeedScratch& sc = ws.scratch();
    const SampleStatics& st = sc.statics;
    const int N = d.solver.samples;
    for (int n = 0; n <= N; ++n) {
      double Mx[kPairs], Mx_dd[kPairs], x[kPairs];
      for (int k = 0; k < kPairs; ++k) {
        const LawTable& L = sc.laws[sc.pairs[k].law];
        const int i = law_index(sc, k, n);
        Mx[k] = L.Mx[i];
        Mx_dd[k] = L.Mx_dd[i];
        x[k] = L.x[i];
      }
      const int plane = sc.laws[sc.pairs[0].law].supporting[n] ? 0 : 1;
      ASSERT_EQ(st.plane[n], plane);
      const SupportStatics s = support_statics(m, plane, x[front_pair(plane)], x[rear_pair(plane)],
                                               sum_over_legs(Mx[0], Mx[1], Mx[2], Mx[3]));
      for (int p = 0; p < 4; ++p) {
        ASSERT_EQ(st.Phi[p][n], s.Phi[p]) << "n " << n;
        ASSERT_EQ(st.N_offset[p][n], s.N_offset[p]) << "n " << n;
      }
      ASSERT_EQ(st.D2[n], sum_over_legs(Mx_dd[0], Mx_dd[1], Mx_dd[2], Mx_dd[3]));
      const double f0 = kQuarter * m.P * m.sin_delta;
      for (int side = 0; side < 2; ++side) {
        ASSERT_EQ(st.E0[side][n], hyp(s.Phi[2 * side], f0));
        ASSERT_EQ(st.cEN[side][n], 1.0 / d.mu * st.E0[side][n] + 0.5 * (s.N_offset[2 * side] + s.N_offset[2 * side + 1]));
      }
    }
  }
}

// The nu-term of (4.22): one leg of each pair presses exactly as friction needs, the other that
// much plus |X|; and the moment balance (4.9): Phi1 = -Phi2, Phi3 = -Phi4.
TEST(SampleStatics, NuTermsAndPhiHaveTheirSigns) {
  for (const Design& d : statics_designs()) {
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(make_model(d), ws, true).has_value());
    const SampleStatics& st = ws.scratch().statics;
    for (int n = 0; n <= d.solver.samples; ++n) {
      EXPECT_EQ(st.Phi[0][n], -st.Phi[1][n]);
      EXPECT_EQ(st.Phi[2][n], -st.Phi[3][n]);
      for (int pair = 0; pair < 2; ++pair) {
        const double a = st.N_offset[2 * pair][n], b = st.N_offset[2 * pair + 1][n];
        EXPECT_TRUE(a >= 0.0 && b >= 0.0 && (a == 0.0 || b == 0.0)) << a << " " << b;
      }
    }
  }
}

TEST(SampleStatics, SegmentsCoverTheStepOncePerPlaneWithFixedOffsets) {
  for (const Design& d : statics_designs()) {
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(make_model(d), ws, true).has_value());
    const SpeedScratch& sc = ws.scratch();
    int next = 0;
    for (const Segment& g : sc.segments) {
      ASSERT_EQ(g.start, next);
      ASSERT_GT(g.len, 0);
      for (int n = g.start; n < g.start + g.len; ++n) {
        ASSERT_EQ(sc.statics.plane[n], g.plane);
        for (int k = 0; k < kPairs; ++k) ASSERT_EQ(law_index(sc, k, n), n + g.offset[k]);
      }
      next = g.start + g.len;
    }
    EXPECT_EQ(next, d.solver.samples + 1);
  }
}

// A robot so heavy that Phi^2 overflows: E0 from the scaled hypotenuse, finite.
TEST(SampleStatics, OverflowingPhiTakesTheScaledHypotenuse) {
  Design d;
  d.m = 1e160;
  d.roll = 0.3;
  const Model m = make_model(d);
  SpeedWorkspace ws;
  ASSERT_FALSE(prepare(m, ws, true).has_value());
  const SampleStatics& st = ws.scratch().statics;
  int big = 0;
  for (int n = 0; n <= d.solver.samples; ++n)
    for (int side = 0; side < 2; ++side) {
      ASSERT_TRUE(std::isfinite(st.E0[side][n]));
      EXPECT_EQ(st.E0[side][n], hyp(st.Phi[2 * side][n], kQuarter * m.P * m.sin_delta));
      big += std::abs(st.Phi[2 * side][n]) > 1e155;
    }
  EXPECT_GT(big, 0);
}

}  // namespace
}  // namespace pw::detail
