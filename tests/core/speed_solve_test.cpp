// The exact speed limit's kappa 1/4 solve, the speed limit (5.5) and the rest check
// (core/speed_solve.cpp): with every sample and column flagged (no screen, no pruning worth the
// name) the solve gives the same root and limit, bit for bit; the speed limit is the brute-force
// minimum of w0 / |dq| over samples and pairs; the rest check names the first sample the
// time-domain step breaks at a crawl.
#include <gtest/gtest.h>

#include <random>

#include "core/speed_stages.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"
#include "tests/support/flag_everything.hpp"

namespace pw::detail {
namespace {

std::vector<Design> designs(KappaRule kappa, unsigned seed) {
  std::mt19937 rng(seed);  // the seed, for a failure's report
  std::vector<Design> out{Design{}};
  for (int k = 0; k < 60; ++k) {
    Design d = testing::random_design(rng);
    d.solver.samples = 40 + 3 * k;
    d.solver.kappa = kappa;
    out.push_back(d);
  }
  return out;
}

using pw_test::flag_everything;  // tests/support/flag_everything.hpp

TEST(SpeedSolve, QuarterScreenedEqualsUnscreened) {
  int solved = 0;
  for (const Design& d : designs(KappaRule::Quarter, 20261222)) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(m, ws, true).has_value());
    SpeedScratch& sc = ws.scratch();
    Candidate start;
    start.u = d.solver.v_max / d.s;
    speed_limit_bound(m, sc, start);
    screen_quarter(m, sc, start.u);
    if (rest_violation(m, sc, true, true)) continue;
    const Candidate screened = solve_quarter(m, sc, start);
    flag_everything(sc);
    const Candidate all = solve_quarter(m, sc, start);
    ASSERT_EQ(screened.u, all.u) << "design " << solved;
    ASSERT_EQ(screened.key, all.key);
    ASSERT_EQ(screened.binding.leg, all.binding.leg);
    ASSERT_EQ(screened.binding.joint, all.binding.joint);
    ASSERT_EQ(screened.binding.condition, all.binding.condition);
    ASSERT_EQ(screened.binding.sample, all.binding.sample);
    ++solved;
  }
  EXPECT_GT(solved, 40);
}

TEST(SpeedSolve, SpeedLimitBoundIsTheSmallestW0OverDqBySampleThenPair) {
  for (const Design& d : designs(KappaRule::Quarter, 5)) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(m, ws, true).has_value());
    const SpeedScratch& sc = ws.scratch();
    Candidate best;
    speed_limit_bound(m, sc, best);
    // Brute force: joint by joint, the largest |dq| over (sample, pair), first sample, then first pair.
    Candidate want;
    for (int j = 0; j < 2; ++j) {
      double dq_max = 0.0;
      int n_max = -1, k_max = -1;
      for (int n = 0; n <= d.solver.samples; ++n)
        for (int k = 0; k < kPairs; ++k)
          if (std::abs(dq_at(sc, k, j, n)) > dq_max) {
            dq_max = std::abs(dq_at(sc, k, j, n));
            n_max = n;
            k_max = k;
          }
      take(want, drive_of(m, j).max_speed / dq_max, j - 2, n_max, leg_of(k_max, 0), j, LimitCondition::SpeedLimit,
           d.solver.samples);
    }
    EXPECT_EQ(best.u, want.u);
    EXPECT_EQ(best.binding.sample, want.binding.sample);
    EXPECT_EQ(best.binding.leg, want.binding.leg);
    EXPECT_EQ(best.binding.joint, want.binding.joint);
    // At that speed the time-domain step is exactly at (5.5) there: w0 - |q'| = 0 within round-off.
    const StepTrajectory st = simulate_step(m, best.u * d.s);
    const std::size_t idx = StepTrajectory::at(best.binding.sample, best.binding.leg, best.binding.joint);
    EXPECT_NEAR(speed_slack(drive_of(m, best.binding.joint), st.qdot[idx]), 0.0, 1e-9);
  }
}

// Heavy robots held up by weak drives: the rest check's sample is the first at which the step,
// walked at a crawl (inertia negligible), has a torque beyond the envelope at q' ~ 0.
TEST(SpeedSolve, RestViolationIsTheFirstSampleTheStepBreaksAtACrawl) {
  int at_rest = 0;
  for (KappaRule kappa : {KappaRule::Quarter, KappaRule::MinMax})
    for (double body : {20.0, 25.0, 30.0, 40.0}) {
      Design d;
      d.m = body;
      d.solver.kappa = kappa;
      const Model m = make_model(d);
      SpeedWorkspace ws;
      ASSERT_FALSE(prepare(m, ws, true).has_value());
      const auto rest = rest_violation(m, ws.scratch(), kappa == KappaRule::Quarter, false);
      const StepTrajectory st = simulate_step(m, 1e-7);
      int first = -1;
      for (int n = 0; n < st.n_samples && first < 0; ++n)
        for (int i = 0; i < kLegs; ++i)
          for (int j = 0; j < 2; ++j)
            if (std::abs(st.torque[StepTrajectory::at(n, i, j)]) > drive_of(m, j).current_torque) first = n;
      ASSERT_EQ(rest.has_value(), first >= 0) << body;
      if (!rest) continue;
      ++at_rest;
      EXPECT_EQ(rest->sample, first) << body;
      EXPECT_EQ(rest->condition, LimitCondition::CurrentLimit);
      const std::size_t idx = StepTrajectory::at(first, rest->leg, rest->joint);
      EXPECT_GT(std::abs(st.torque[idx]), drive_of(m, rest->joint).current_torque);
    }
  EXPECT_GE(at_rest, 4);
}

}  // namespace
}  // namespace pw::detail
