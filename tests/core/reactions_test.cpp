// Support reactions (4.9)-(4.22): they satisfy the whole-robot balance (4.1)-(4.6) to round-off
// and the friction cone (2.9); kappa "minmax" minimises the largest normal force.
#include "core/reactions.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace pw {
namespace {

struct Case {
  double alpha, delta, x_front, x_rear, sum_Mx, D;
  int plane;
};

void expect_balance(const Model& m, const Case& c) {
  const SupportStatics st = support_statics(m, c.plane, c.x_front, c.x_rear, c.sum_Mx);
  const auto r = support_reactions(m, st, c.D);
  const Design& d = m.design;
  const int o = c.plane == 0 ? 0 : 4;
  const double P = m.P, a = d.a, b = d.b;
  const double al = c.plane == 0 ? c.alpha : c.alpha - M_PI / 2;  // section 4
  const double S = d.g * (c.sum_Mx + 4 * (d.m1 + d.m2) * (a + b));
  const double ca = std::cos(al), sa = std::sin(al), cd = std::cos(c.delta), sd = std::sin(c.delta);
  const auto& F1 = r[o], &F2 = r[o + 1], &F3 = r[o + 2], &F4 = r[o + 3];
  const double tol = 1e-10 * P;
  EXPECT_NEAR(F1.F + F2.F + F3.F + F4.F, P * sd + c.D, tol);                        // (4.1)
  EXPECT_NEAR(F1.N - F2.N + F3.N - F4.N, P * ca * cd, tol);                         // (4.2)
  EXPECT_NEAR(F1.Phi - F2.Phi + F3.Phi - F4.Phi, -P * sa * cd, tol);                // (4.3)
  EXPECT_NEAR(F1.Phi + F2.Phi + F3.Phi + F4.Phi, 0.0, tol);                         // (4.4)
  EXPECT_NEAR((F2.Phi - F1.Phi) * (c.x_front + a) + (F4.Phi - F3.Phi) * (c.x_rear + b), S * sa * cd, tol);  // (4.5)
  EXPECT_NEAR((F1.N - F2.N) * (c.x_front + a) + (F3.N - F4.N) * (c.x_rear + b) +
                  (F1.F - F2.F + F3.F - F4.F) * (m.h + d.d),
              S * ca * cd, tol);                                                     // (4.6)
  for (int i = 0; i < kLegs; ++i) {
    if (i >= o && i < o + 4) {
      EXPECT_GE(r[i].N, 0.0);                                                        // (2.9)
      EXPECT_LE(std::hypot(r[i].F, r[i].Phi), d.mu * r[i].N * (1 + 1e-12) + 1e-12);
    } else {
      EXPECT_EQ(r[i].F, 0.0);  // swinging legs carry nothing
      EXPECT_EQ(r[i].N, 0.0);
      EXPECT_EQ(r[i].Phi, 0.0);
    }
  }
}

TEST(Reactions, SatisfyTheBalanceEquationsAndTheFrictionCone) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-M_PI / 2, M_PI / 2), xf(-0.12, 0.12), mx(-1.0, 1.0), dd(-30, 30);
  for (KappaRule rule : {KappaRule::Quarter, KappaRule::MinMax})
    for (int k = 0; k < 400; ++k) {
      Design d;
      d.roll = ang(rng);
      d.inclination = ang(rng);
      d.mu = 0.3 + 0.7 * std::abs(mx(rng));
      d.solver.kappa = rule;
      const Model m = make_model(d);
      expect_balance(m, {d.roll, d.inclination, xf(rng), xf(rng), mx(rng), dd(rng), k % 2});
    }
}

TEST(Reactions, QuarterSharesTheAxialLoadEquallyAndMinMaxDoesNoWorse) {
  Design d;
  d.inclination = 0.6;
  d.roll = 0.3;
  const Model quarter = make_model(d);
  d.solver.kappa = KappaRule::MinMax;
  const Model minmax = make_model(d);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xf(-0.12, 0.12), mx(-1.0, 1.0), dd(-60, 60);
  for (int k = 0; k < 200; ++k) {
    const int plane = k % 2;
    const double xa = xf(rng), xb = xf(rng), smx = mx(rng), D = dd(rng);
    const SupportStatics st = support_statics(quarter, plane, xa, xb, smx);
    const auto rq = support_reactions(quarter, st, D);
    const auto rm = support_reactions(minmax, st, D);
    const int o = plane * 4;
    EXPECT_NEAR(rq[o].F, rq[o + 2].F, 1e-12);  // kappa1 = kappa2 = 1/4 (4.12)
    auto maxN = [&](const std::array<FootReaction, kLegs>& r) {
      return std::max({r[o].N, r[o + 1].N, r[o + 2].N, r[o + 3].N});
    };
    EXPECT_LE(maxN(rm), maxN(rq) + 1e-9);
    // No kappa1 on a fine grid does better than the chosen one.
    const double Q = minmax.P * minmax.sin_delta + D;
    double best = 1e300;
    for (int g = 0; g <= 1000; ++g) {
      const double k1 = 0.5 * g / 1000.0;
      double worst = 0;
      for (int j = 0; j < 4; ++j) {
        const double F = (j < 2 ? k1 : 0.5 - k1) * Q;
        worst = std::max(worst, std::sqrt(st.Phi[j] * st.Phi[j] + F * F) / d.mu + st.N_offset[j]);
      }
      best = std::min(best, worst);
    }
    EXPECT_LE(maxN(rm), best + 1e-9);
  }
}

}  // namespace
}  // namespace pw
