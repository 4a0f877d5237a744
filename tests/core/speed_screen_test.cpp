// The exact speed limit's screens (core/speed_screen.cpp): a (sample, pair, joint) they clear
// stays inside the envelope at every speed up to U, checked against the time-domain step
// (core/step.cpp, an independent evaluation of the same physics); the binding limit's column is
// always flagged; a design far from its limits is cleared everywhere.
#include <gtest/gtest.h>

#include <random>

#include "core/speed_stages.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"

namespace pw::detail {
namespace {

std::vector<Design> screen_designs() {
  std::mt19937 rng(20261221);  // the seed, for a failure's report
  std::vector<Design> out{Design{}};
  Design mm;
  mm.solver.kappa = KappaRule::MinMax;
  out.push_back(mm);
  for (int k = 0; k < 40; ++k) {
    Design d = testing::random_design(rng);
    d.solver.samples = 40 + 3 * k;
    d.solver.kappa = k % 2 ? KappaRule::MinMax : KappaRule::Quarter;
    out.push_back(d);
  }
  return out;
}

// The screens' bound U (the cap, then the speed limit) and the screen at it, as max_speed_exact runs them.
double screen(const Model& m, SpeedWorkspace& ws) {
  EXPECT_FALSE(prepare(m, ws, true).has_value());
  SpeedScratch& sc = ws.scratch();
  Candidate best;
  best.u = m.design.solver.v_max / m.design.s;
  speed_limit_bound(m, sc, best);
  if (m.design.solver.kappa == KappaRule::Quarter) {
    screen_quarter(m, sc, best.u);
  } else {
    build_rest_forces(m, sc);
    screen_minmax(m, sc, best.u);
  }
  return best.u;
}

TEST(SpeedScreen, ClearedColumnsStayInsideTheEnvelopeUpToU) {
  int cleared = 0, designs_checked = 0;
  for (const Design& d : screen_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    const double U = screen(m, ws);
    const SpeedScratch& sc = ws.scratch();
    if (!std::isfinite(U) || U * d.s > 1e3) continue;
    ++designs_checked;
    for (int i = 1; i <= 24; ++i) {
      const double v = U * d.s * (i / 24.0) * (1.0 - 1e-9);
      const StepTrajectory st = simulate_step(m, v);
      ASSERT_TRUE(st.ok) << st.problem;
      for (int n = 0; n < st.n_samples; ++n) {
        const int columns = failed_columns(sc, n);
        for (int leg = 0; leg < kLegs; ++leg)
          for (int j = 0; j < 2; ++j) {
            if (columns >> column_bit(pair_of_leg(leg), j) & 1) continue;
            const std::size_t idx = StepTrajectory::at(n, leg, j);
            const DriveLimits& dl = drive_of(m, j);
            const double slack = torque_slack(dl, st.qdot[idx], st.torque[idx]);
            ASSERT_GE(slack, -1e-9 * dl.stall_torque) << "n " << n << " leg " << leg << " joint " << j << " v " << v;
            cleared += i == 1;
          }
      }
    }
  }
  EXPECT_GT(designs_checked, 30);
  EXPECT_GT(cleared, 30000);  // most columns are cleared (some 66,000 here), and each was checked
}

// The limit that binds must have been flagged at its sample (else it could not have been solved).
TEST(SpeedScreen, TheBindingColumnIsFlagged) {
  int checked = 0;
  for (const Design& d : screen_designs()) {
    SpeedWorkspace ws;
    const SpeedResult r = max_speed_exact(make_model(d), ws, {.margins = false});
    if (r.status != SpeedStatus::Feasible && r.status != SpeedStatus::AtRest) continue;
    if (r.binding.condition == LimitCondition::SpeedLimit) continue;
    const SpeedScratch& sc = ws.scratch();
    EXPECT_TRUE(failed_columns(sc, r.binding.sample) >> column_bit(pair_of_leg(r.binding.leg), r.binding.joint) & 1);
    EXPECT_TRUE(std::binary_search(sc.flagged.begin(), sc.flagged.end(), r.binding.sample));
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

// Drives ten times stronger, capped at 1 mm/s: nothing can break, nothing is flagged.
TEST(SpeedScreen, NothingIsFlaggedFarFromTheLimits) {
  for (KappaRule kappa : {KappaRule::Quarter, KappaRule::MinMax}) {
    Design d;
    d.solver.kappa = kappa;
    d.solver.v_max = 0.001;
    for (DriveLimits* dl : {&d.hip, &d.knee}) {
      dl->current_torque *= 10;
      dl->braking_torque *= 10;
      dl->stall_torque *= 10;
    }
    SpeedWorkspace ws;
    screen(make_model(d), ws);
    EXPECT_TRUE(ws.scratch().flagged.empty()) << word(kappa);
    EXPECT_EQ(max_speed_exact(make_model(d), ws).status, SpeedStatus::Capped);
  }
}

}  // namespace
}  // namespace pw::detail
