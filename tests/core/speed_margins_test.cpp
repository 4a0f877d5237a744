// The exact speed limit's margins (core/speed_margins.cpp): the vectorised per-column loops give,
// bit for bit, the smallest envelope_slack over samples of the torques torque_quarter and
// torque_minmax give one at a time; and they agree with the time-domain step at the same speed
// (core/step.cpp, an independent evaluation of the same physics).
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "core/speed_stages.hpp"
#include "core/step.hpp"
#include "tests/core/random_design.hpp"

namespace pw::detail {
namespace {

std::vector<Design> margin_designs() {
  std::mt19937 rng(20261226);  // the seed, for a failure's report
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
  Design heavy;  // Phi^2 beyond double: the scalar path of the kappa 1/4 loop
  heavy.m = 1e160;
  heavy.roll = 0.3;
  out.push_back(heavy);
  return out;
}

// Margins one sample at a time, from the exact pass's own torque functions.
SpeedResult scalar_margins(const Model& m, const SpeedScratch& sc, double u) {
  SpeedResult r;
  for (auto& a : r.speed_margin) a = {INFINITY, INFINITY};
  for (auto& a : r.torque_margin) a = {INFINITY, INFINITY};
  const bool quarter = m.design.solver.kappa == KappaRule::Quarter;
  for (int n = 0; n <= sc.samples; ++n) {
    const PlaceForces f = quarter ? PlaceForces{} : minmax_forces(m, sc.statics, n, u);
    for (int k = 0; k < kPairs; ++k)
      for (int j = 0; j < 2; ++j) {
        const JointAt J = joint_at(sc, k, j, n);
        for (int l = 0; l < 2; ++l) {
          const double M = quarter ? torque_quarter(m, sc, n, k, l, J, u) : torque_minmax(sc, n, k, l, J, u, f);
          const EnvelopeSlack s = envelope_slack(drive_of(m, j), u * J.dq, M);
          const int i = leg_of(k, l);
          r.speed_margin[i][j] = std::min(r.speed_margin[i][j], s.speed);
          r.torque_margin[i][j] = std::min(r.torque_margin[i][j], s.torque);
        }
      }
  }
  return r;
}

TEST(SpeedMargins, VectorLoopsGiveTheScalarMarginsBitForBit) {
  for (const Design& d : margin_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    const SpeedResult e = max_speed_exact(m, ws, {.margins = false});
    ASSERT_TRUE(e.feasible);
    SpeedScratch& sc = ws.scratch();
    for (double f : {0.0, 0.5, 1.0}) {
      const double u = f * e.V_exact / d.s;
      SpeedResult r;
      fill_margins(m, sc, u, r);
      const SpeedResult want = scalar_margins(m, sc, u);
      for (int i = 0; i < kLegs; ++i)
        for (int j = 0; j < 2; ++j) {
          ASSERT_EQ(r.speed_margin[i][j], want.speed_margin[i][j]) << "leg " << i << " joint " << j << " f " << f;
          ASSERT_EQ(r.torque_margin[i][j], want.torque_margin[i][j]) << "leg " << i << " joint " << j << " f " << f;
        }
    }
  }
}

TEST(SpeedMargins, AgreeWithTheTimeDomainStep) {
  int compared = 0;
  for (const Design& d : margin_designs()) {
    const Model m = make_model(d);
    SpeedWorkspace ws;
    const SpeedResult e = max_speed_exact(m, ws);  // margins at V_exact
    if (e.status != SpeedStatus::Feasible) continue;
    const StepTrajectory st = simulate_step(m, e.V_exact);
    ASSERT_TRUE(st.ok);
    for (int i = 0; i < kLegs; ++i)
      for (int j = 0; j < 2; ++j) {
        double speed = INFINITY, torque = INFINITY;
        for (int n = 0; n < st.n_samples; ++n) {
          const std::size_t idx = StepTrajectory::at(n, i, j);
          const EnvelopeSlack s = envelope_slack(drive_of(m, j), st.qdot[idx], st.torque[idx]);
          speed = std::min(speed, s.speed);
          torque = std::min(torque, s.torque);
        }
        const DriveLimits& dl = drive_of(m, j);
        EXPECT_NEAR(e.speed_margin[i][j], speed, 1e-9 * dl.max_speed) << "leg " << i << " joint " << j;
        EXPECT_NEAR(e.torque_margin[i][j], torque, 1e-9 * dl.stall_torque) << "leg " << i << " joint " << j;
      }
    ++compared;
  }
  EXPECT_GT(compared, 20);
}

}  // namespace
}  // namespace pw::detail
