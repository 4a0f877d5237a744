// The exact speed limit's kinematic pass (core/kinematic_pass.cpp): its tables hold, bit for bit,
// what the scalar functions (foot_law_at, inverse_kinematics, joint_rates, leg_mass_moment,
// motion_terms) give sample by sample; pairs read the right law at the right sample; the first
// sample out of reach is the one inverse_kinematics refuses.
#include <gtest/gtest.h>

#include <random>

#include "core/gait.hpp"
#include "core/leg_setup.hpp"
#include "core/speed_stages.hpp"
#include "tests/core/random_design.hpp"

namespace pw::detail {
namespace {

// Random designs (every parameter, x2 and gamma per pair), even and odd sample counts.
std::vector<Design> pass_designs() {
  std::mt19937 rng(20261219);  // the seed, for a failure's report
  std::vector<Design> out{Design{}};
  for (int k = 0; k < 40; ++k) {
    Design d = testing::random_design(rng);
    d.solver.samples = 40 + 7 * k;  // even and odd
    out.push_back(d);
  }
  Design odd;
  odd.solver.samples = 101;
  out.push_back(odd);
  return out;
}

TEST(KinematicPass, TablesAreTheScalarFunctionsSampleBySample) {
  for (const Design& d : pass_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_TRUE(kinematic_pass(m, ws));
    SpeedScratch& sc = ws.scratch();
    const int N = d.solver.samples;
    for (int l = 0; l < sc.n_laws; ++l) compute_motion_terms(m, sc.laws[l]);
    const LegLengths len = leg_lengths(m);
    const LegInertia inertia = leg_inertia(m);
    for (int l = 0; l < sc.n_laws; ++l) {
      const LawTable& L = sc.laws[l];
      for (int n = 0; n <= N; ++n) {
        const FootState f = foot_law_at(m, L.x2, leg_phase(L.pair, double(n) / N));
        ASSERT_EQ(L.x[n], f.x);
        ASSERT_EQ(L.dx[n], f.dx);
        ASSERT_EQ(L.ddx[n], f.ddx);
        ASSERT_EQ(L.y[n], f.y);
        ASSERT_EQ(L.dy[n], f.dy);
        ASSERT_EQ(L.ddy[n], f.ddy);
        ASSERT_EQ(bool(L.supporting[n]), f.supporting);
        const auto t = inverse_kinematics(len, f.x, f.y, L.gamma);
        ASSERT_TRUE(t.has_value());
        ASSERT_EQ(L.s1[n], t->s1);
        ASSERT_EQ(L.c1[n], t->c1);
        ASSERT_EQ(L.s2[n], t->s2);
        ASSERT_EQ(L.c2[n], t->c2);
        ASSERT_EQ(L.sp[n], t->sp);
        ASSERT_EQ(L.cp[n], t->cp);
        const JointRates r = joint_rates(len, *t, f.dx, f.dy, f.ddx, f.ddy);
        ASSERT_EQ(L.dq1[n], r.dq1);
        ASSERT_EQ(L.dq2[n], r.dq2);
        ASSERT_EQ(L.ddq1[n], r.ddq1);
        ASSERT_EQ(L.ddq2[n], r.ddq2);
        const LegMassMoment mm = leg_mass_moment(inertia, *t);
        ASSERT_EQ(L.Mx[n], mm.Mx);
        ASSERT_EQ(L.dMx1[n], mm.dMx_dq1);
        ASSERT_EQ(L.dMx2[n], mm.dMx_dq2);
        ASSERT_EQ(L.dMy1[n], mm.dMy_dq1);
        ASSERT_EQ(L.dMy2[n], mm.dMy_dq2);
        ASSERT_EQ(L.Mx_dd[n], leg_mass_moment_x_dd(inertia, *t, r));
        const TorqueTerms k = motion_terms(inertia, *t, r);
        for (int j = 0; j < 2; ++j) {
          ASSERT_EQ(L.inertial[j][n], k.inertial[j]);
          ASSERT_EQ(L.arm_F[j][n], k.arm_F[j]);
          ASSERT_EQ(L.arm_N[j][n], k.arm_N[j]);
        }
      }
    }
  }
}

// Pair k at sample n reads its law at law_index: the foot law of its own x2 and gamma at its own
// leg phase (pairs (5,6), (7,8) half a period later).
TEST(KinematicPass, EveryPairReadsItsOwnFootLaw) {
  for (const Design& d : pass_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_TRUE(kinematic_pass(m, ws));
    const SpeedScratch& sc = ws.scratch();
    const int N = d.solver.samples;
    for (int k = 0; k < kPairs; ++k) {
      const LawTable& L = sc.laws[sc.pairs[k].law];
      ASSERT_EQ(L.x2, d.x2[k]);
      ASSERT_EQ(L.gamma, d.gamma[k]);
      for (int n = 0; n <= N; ++n) {
        const FootState f = foot_law_phase(m, k, leg_phase(k, double(n) / N));
        const int i = law_index(sc, k, n);
        EXPECT_NEAR(L.x[i], f.x, 1e-15) << "pair " << k << " n " << n;  // the shifted phase may round apart
        EXPECT_NEAR(L.y[i], f.y, 1e-15) << "pair " << k << " n " << n;
      }
    }
  }
}

TEST(KinematicPass, PairsShareALawWhereTheyCan) {
  Design d;  // the paper's: every pair the same x2 and gamma
  SpeedWorkspace ws;
  ASSERT_TRUE(kinematic_pass(make_model(d), ws));
  EXPECT_EQ(ws.scratch().n_laws, 1);  // N = 100 even: pairs (5,6), (7,8) read it N/2 later
  d.solver.samples = 101;
  ASSERT_TRUE(kinematic_pass(make_model(d), ws));
  EXPECT_EQ(ws.scratch().n_laws, 2);  // odd: the shifted phases are no samples
  d.solver.samples = 100;
  d.x2[3] = 0.07;
  d.gamma[1] = -1;
  ASSERT_TRUE(kinematic_pass(make_model(d), ws));
  EXPECT_EQ(ws.scratch().n_laws, 3);
}

// Out of reach (1.6): the pass stops at the first sample, in sample order, that inverse_kinematics
// refuses, and names its pair.
TEST(KinematicPass, FirstSampleOutOfReachIsTheOneInverseKinematicsRefuses) {
  int checked = 0;
  for (double x2 : {0.2, 0.25, -0.2}) {
    Design d;
    d.x2 = {0.08, 0.08, 0.08, x2};
    const Model m = make_model(d);
    SpeedWorkspace ws;
    EXPECT_FALSE(kinematic_pass(m, ws));
    const SpeedScratch& sc = ws.scratch();
    int first = -1;
    const int N = d.solver.samples;
    for (int n = 0; n <= N && first < 0; ++n) {
      const FootState f = foot_law_at(m, x2, leg_phase(3, double(n) / N));
      if (!inverse_kinematics(leg_lengths(m), f.x, f.y, d.gamma[3])) first = n;
    }
    ASSERT_GE(first, 0);
    EXPECT_EQ(sc.bad_sample, first) << x2;
    EXPECT_EQ(sc.bad_pair, 3) << x2;
    ++checked;
  }
  EXPECT_EQ(checked, 3);
}

}  // namespace
}  // namespace pw::detail
