// The exact speed limit's kappa "minmax" solve (core/minmax_solve.cpp): its reactions at u are
// those of core/reactions.hpp (support_reactions with D = D2 u^2; N one rounding apart, the
// product by 1/mu); the screened solve gives the same root and limit as one over every sample and
// column, bit for bit; and the root is the first violation a fine scan of the time-domain step sees.
#include <gtest/gtest.h>

#include <random>

#include "core/reactions.hpp"
#include "core/speed_stages.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"
#include "tests/support/flag_everything.hpp"

namespace pw::detail {
namespace {

std::vector<Design> designs(unsigned seed, int count) {
  std::mt19937 rng(seed);  // the seed, for a failure's report
  std::vector<Design> out;
  Design paper;
  paper.solver.kappa = KappaRule::MinMax;
  out.push_back(paper);
  for (int k = 0; k < count; ++k) {
    Design d = testing::random_design(rng);
    d.solver.samples = 40 + 3 * k;
    d.solver.kappa = KappaRule::MinMax;
    out.push_back(d);
  }
  return out;
}

TEST(MinmaxSolve, ReactionsAreSupportReactionsAtQOfU) {
  for (const Design& d : designs(20261223, 30)) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(m, ws, true).has_value());
    const SampleStatics& st = ws.scratch().statics;
    for (int n = 0; n <= d.solver.samples; ++n)
      for (double u : {0.0, 0.3, 1.7}) {
        SupportStatics s{};
        s.plane = st.plane[n];
        for (int p = 0; p < 4; ++p) {
          s.Phi[p] = st.Phi[p][n];
          s.N_offset[p] = st.N_offset[p][n];
        }
        const auto want = support_reactions(m, s, st.D2[n] * u * u);
        const PlaceForces f = minmax_forces(m, st, n, u);
        const int first = s.plane == 0 ? 0 : 4;
        for (int p = 0; p < 4; ++p) {
          ASSERT_EQ(f.F[p], want[std::size_t(first + p)].F) << "n " << n << " u " << u;
          ASSERT_NEAR(f.N[p], want[std::size_t(first + p)].N, 4e-16 * std::abs(f.N[p])) << "n " << n << " u " << u;
        }
      }
  }
}

using pw_test::flag_everything;  // tests/support/flag_everything.hpp

TEST(MinmaxSolve, ScreenedEqualsUnscreened) {
  int solved = 0;
  for (const Design& d : designs(20261224, 40)) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    ASSERT_FALSE(prepare(m, ws, true).has_value());
    SpeedScratch& sc = ws.scratch();
    Candidate start;
    start.u = d.solver.v_max / d.s;
    speed_limit_bound(m, sc, start);
    build_rest_forces(m, sc);
    screen_minmax(m, sc, start.u);
    if (rest_violation(m, sc, false, true)) continue;
    const Candidate screened = solve_minmax(m, sc, start);
    flag_everything(sc);
    const Candidate all = solve_minmax(m, sc, start);
    ASSERT_EQ(screened.u, all.u) << "design " << solved;
    ASSERT_EQ(screened.binding.leg, all.binding.leg);
    ASSERT_EQ(screened.binding.joint, all.binding.joint);
    ASSERT_EQ(screened.binding.condition, all.binding.condition);
    ASSERT_EQ(screened.binding.sample, all.binding.sample);
    ++solved;
  }
  EXPECT_GT(solved, 25);
}

// Random designs this time (speed_honesty_test does the paper's grid): below V_exact the step
// keeps every limit at 200 speeds, just above it one breaks.
TEST(MinmaxSolve, RootIsTheFirstViolationOfAFineScan) {
  int checked = 0;
  for (const Design& d : designs(20261225, 25)) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    const SpeedResult r = max_speed_exact(m, ws, {.margins = false});
    if (r.status != SpeedStatus::Feasible) continue;
    ++checked;
    for (int k = 1; k <= 200; ++k) {
      const double v = r.V_exact * k / 200.0 * (1.0 - 1e-9);
      ASSERT_TRUE(check_limits(m, simulate_step(m, v)).ok) << "design " << checked << " k " << k;
    }
    const LimitsCheck above = check_limits(m, simulate_step(m, r.V_exact * (1.0 + 1e-7)));
    EXPECT_FALSE(above.ok);
    EXPECT_EQ(above.sample, r.binding.sample);
  }
  EXPECT_GT(checked, 10);
}

}  // namespace
}  // namespace pw::detail
