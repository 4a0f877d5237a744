// The step from the exact speed limit's tables (core/scaled_step.cpp) against the time-domain
// step (core/step.cpp), the paper's simulation sample by sample: the same arrays to rounding for
// random designs, sample counts, kappa rules and speeds; at V it meets the drive limits; a step
// that breaks off is the time-domain step's, bit for bit; one workspace serves any design.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"

namespace pw {
namespace {

constexpr unsigned kSeed = 20261218;  // the random designs' seed, for a failure's report

std::vector<Design> step_designs() {
  std::mt19937 rng(kSeed);
  std::vector<Design> out{Design{}};
  Design odd;
  odd.solver.samples = 101;
  out.push_back(odd);
  Design minmax;
  minmax.solver.kappa = KappaRule::MinMax;
  out.push_back(minmax);
  for (int k = 0; k < 60; ++k) {
    Design d = testing::random_design(rng);
    d.solver.samples = 40 + 7 * k;  // even and odd
    out.push_back(d);
  }
  return out;
}

// Largest |a - b| over an array, relative to the array's largest |b| (absolute below 1).
template <class A>
double worst_difference(const A& a, const A& b) {
  double diff = 0.0, scale = 1.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff = std::max(diff, std::abs(double(a[i]) - double(b[i])));
    scale = std::max(scale, std::abs(double(b[i])));
  }
  return diff / scale;
}

void expect_close(const StepTrajectory& got, const StepTrajectory& ref, double tol, const std::string& what) {
  ASSERT_EQ(got.ok, ref.ok) << what;
  EXPECT_EQ(got.t, ref.t) << what;
  EXPECT_EQ(got.supporting, ref.supporting) << what;
  EXPECT_LE(worst_difference(got.q, ref.q), tol) << what << ": q";
  EXPECT_LE(worst_difference(got.qdot, ref.qdot), tol) << what << ": qdot";
  EXPECT_LE(worst_difference(got.qddot, ref.qddot), tol) << what << ": qddot";
  EXPECT_LE(worst_difference(got.torque, ref.torque), tol) << what << ": torque";
  EXPECT_LE(worst_difference(got.foot, ref.foot), tol) << what << ": foot";
  EXPECT_LE(worst_difference(got.reaction, ref.reaction), tol) << what << ": reaction";
}

TEST(ScaledStep, EqualsTheTimeDomainStepToRounding) {
  SpeedWorkspace ws;  // one for all designs
  int k = 0, compared = 0;
  for (const Design& d : step_designs()) {
    const Model m = make_model(d);
    const SpeedResult r = max_speed(m, ws);
    for (double v : {r.V, 0.5 * r.V, 0.013, 0.4}) {
      if (!(v > 0.0)) continue;
      const std::string what = "design " + std::to_string(k) + " (seed " + std::to_string(kSeed) + "), v = " + std::to_string(v);
      const StepTrajectory ref = simulate_step(m, v);
      ASSERT_TRUE(ref.ok) << what << ": " << ref.problem;
      expect_close(scaled_step(m, v, ws), ref, 1e-11, what);  // seen: 6e-14
      ++compared;
    }
    ++k;
  }
  EXPECT_GT(compared, 150);
}

TEST(ScaledStep, AtVMeetsTheDriveLimits) {
  SpeedWorkspace ws;
  int checked = 0;
  for (const Design& d : step_designs()) {
    const Model m = make_model(d);
    const SpeedResult r = max_speed(m, ws);
    if (!(r.V > 0.0)) continue;
    const StepTrajectory st = scaled_step(m, r.V, ws);
    ASSERT_TRUE(st.ok) << st.problem;
    const LimitsCheck c = check_limits(m, st, kRoundingTolerance);
    EXPECT_TRUE(c.ok) << "V = " << r.V << ": leg " << c.leg + 1 << " joint " << c.joint << " at sample " << c.sample;
    ++checked;
  }
  EXPECT_GT(checked, 30);
}

TEST(ScaledStep, AStepThatBreaksOffIsTheTimeDomainStepBitForBit) {
  Design d;
  d.x2[2] = 0.6;  // pair (5,6)'s touchdown far beyond reach: the step breaks off at its first sample
  const Model m = make_model(d);
  SpeedWorkspace ws;
  const StepTrajectory ref = simulate_step(m, 0.05), got = scaled_step(m, 0.05, ws);
  ASSERT_FALSE(ref.ok);
  EXPECT_FALSE(got.ok);
  EXPECT_EQ(got.problem, ref.problem);
  EXPECT_NE(got.problem.find("out of reach"), std::string::npos) << got.problem;
  EXPECT_EQ(got.t, ref.t);
  EXPECT_EQ(got.q, ref.q);
  EXPECT_EQ(got.torque, ref.torque);
  EXPECT_EQ(got.reaction, ref.reaction);
  EXPECT_EQ(got.supporting, ref.supporting);
}

TEST(ScaledStep, OneWorkspaceGivesWhatAFreshOneGives) {
  SpeedWorkspace shared;
  for (const Design& d : step_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace fresh;
    const StepTrajectory a = scaled_step(m, 0.02, shared), b = scaled_step(m, 0.02, fresh);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.torque, b.torque);
    EXPECT_EQ(a.reaction, b.reaction);
  }
}

}  // namespace
}  // namespace pw
