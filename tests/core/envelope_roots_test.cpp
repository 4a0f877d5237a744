// The drive envelope along u and the first violation of one condition (core/envelope_roots.cpp):
// known answers, the conditions against the envelope's point form (envelope_slack), and the roots
// and lower bounds against an independent computation (a dense scan of g, then bisection on g).
#include "core/envelope_roots.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace pw::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const DriveLimits kHip{1.363, 43.0, 68.0, 276.0};

Condition quadratic(double c0, double c1, double c2) { return {c0, c1, c2, 0.0, {}, LimitCondition::CurrentLimit}; }

// The first u in (0, U] with g(u) < 0 by brute force: a scan of M points, then bisection on g.
double scan_first_violation(const Condition& g, double U, int M = 20000) {
  double prev = 0.0;
  for (int i = 1; i <= M; ++i) {
    const double u = U * double(i) / M;
    if (g(u) < 0.0) {
      double a = prev, b = u;  // g(a) >= 0 > g(b)
      for (int k = 0; k < 200 && b - a > 0.0; ++k) {
        const double m = 0.5 * (a + b);
        if (!(m > a && m < b)) break;
        (g(m) < 0.0 ? b : a) = m;
      }
      return a;
    }
    prev = u;
  }
  return kInf;
}

TEST(EnvelopeRoots, QuadraticKnownAnswers) {
  // g = (1 - u)(2 - u) = 2 - 3u + u^2: negative on (1, 2).
  const Condition g = quadratic(2.0, -3.0, 1.0);
  EXPECT_NEAR(first_violation(g, 3.0), 1.0, 4e-16);
  EXPECT_LE(first_violation(g, 3.0), 1.0);
  EXPECT_EQ(first_violation(g, 0.9), kInf);
  EXPECT_NEAR(first_violation(g, 1.5), 1.0, 4e-16);
  // A double root: g = (u - 1)^2 touches 0 and never turns negative.
  EXPECT_EQ(first_violation(quadratic(1.0, -2.0, 1.0), 5.0), kInf);
  // Linear: 1 - 4u, and a constant that never breaks.
  EXPECT_NEAR(first_violation(quadratic(1.0, -4.0, 0.0), 1.0), 0.25, 1e-16);
  EXPECT_EQ(first_violation(quadratic(1.0, 0.0, 0.0), 1e300), kInf);
  // A violation narrower than a scan's grid: negative only on (1, 1 + 1e-6), by at most 2.5e-13
  // (above the round-off of g, 4e-16); the root to round-off over the slope there, 1e-6.
  const Condition narrow = quadratic(1.0 + 1e-6, -(2.0 + 1e-6), 1.0);
  EXPECT_NEAR(first_violation(narrow, 10.0), 1.0, 1e-9);
  EXPECT_EQ(scan_first_violation(narrow, 10.0, 1001), kInf);  // no grid point in the window
  // Huge and tiny scales: g = 1e200 (1 - u / 1e-100).
  EXPECT_NEAR(first_violation(quadratic(1e200, -1e300, 0.0), 1.0), 1e-100, 1e-115);
}

TEST(EnvelopeRoots, WithTheReactionTermKnownAnswer) {
  // g(u) = 5 - E(u), E = sqrt(3^2 + (0 + 1 u^2)^2): E = 5 at u^2 = 4, u = 2.
  const Condition g{5.0, 0.0, 0.0, -1.0, {3.0, 0.0, 1.0}, LimitCondition::MotorLine};
  EXPECT_NEAR(first_violation(g, 10.0), 2.0, 1e-15);
  EXPECT_EQ(first_violation(g, 1.9), kInf);
  // gamma > 0 with a polynomial part falling faster: 10 - 4u^2 + E(u), E >= 3: E = 4 u^2 - 10 at
  // (4u^2 - 10)^2 = 9 + u^4, 15 u^4 - 80 u^2 + 91 = 0, u^2 = (80 - sqrt(940)) / 30 is spurious
  // (4u^2 - 10 < 0 there); u^2 = (80 + sqrt(940)) / 30.
  const Condition h{10.0, 0.0, -4.0, 1.0, {3.0, 0.0, 1.0}, LimitCondition::CurrentLimit};
  EXPECT_NEAR(first_violation(h, 10.0), std::sqrt((80.0 + std::sqrt(940.0)) / 30.0), 1e-14);
}

// Random conditions of the exact mode's shape against the brute-force scan: the same first
// violation (or none), where the scan can see it.
TEST(EnvelopeRoots, FirstViolationAgreesWithAScanOnRandomConditions) {
  std::mt19937 rng(20261218);  // the seed, for a failure's report
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int found = 0, none = 0;
  for (int t = 0; t < 3000; ++t) {
    Condition g{std::abs(U(rng)) * 3.0, U(rng), U(rng) * 2.0, t % 3 == 0 ? 0.0 : U(rng), {U(rng), U(rng), U(rng)},
                LimitCondition::CurrentLimit};
    if (g(0.0) < 0.0) g.c0 += -g(0.0) + 0.1;  // the solver's precondition: g(0) >= 0
    const double Umax = 0.5 + 2.0 * std::abs(U(rng));
    const double r = first_violation(g, Umax), s = scan_first_violation(g, Umax);
    if (s == kInf) {
      // No grid point is negative: the solver may still find a window narrower than the grid.
      if (r != kInf) {
        EXPECT_LT(g(std::nextafter(r, kInf) + 4e-16 * r), 1e-12) << "trial " << t;
      } else {
        ++none;
      }
      continue;
    }
    ++found;
    ASSERT_NE(r, kInf) << "trial " << t << " scan " << s;
    EXPECT_LE(r, s + 1e-12 * s) << "trial " << t;  // never later than a violation seen
    // ... and no earlier than a real one: g >= 0 just before r, g < 0 just after.
    EXPECT_GE(g(r * (1 - 1e-9)), -1e-12) << "trial " << t;
    EXPECT_NEAR(r, s, 1e-9 * std::max(1.0, s)) << "trial " << t;
  }
  EXPECT_GT(found, 500);
  EXPECT_GT(none, 200);
}

// The conditions are the envelope: min over them of g(u) >= 0 exactly where envelope_slack's torque
// slack at (u dq, M(u)) is >= 0, with the same piece named.
TEST(EnvelopeRoots, ConditionsAreTheEnvelopesPiecesInU) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int named = 0;
  for (int t = 0; t < 20000; ++t) {
    const double A = 60.0 * U(rng), B = 40.0 * U(rng), C = 20.0 * U(rng), dq = t % 7 == 0 ? 0.0 : 2.0 * U(rng);
    const Reaction e{30.0 * U(rng), 10.0 * U(rng), 10.0 * U(rng)};
    Condition conds[3];
    const int nc = joint_conditions(kHip, A, B, C, dq, e, conds);
    ASSERT_EQ(nc, dq == 0.0 ? 2 : 3);
    const double u = 0.8 * std::abs(U(rng));
    if (u * std::abs(dq) > kHip.max_speed) continue;  // (5.5) apart
    const double M = A + B * u * u + C * e.at(u);
    const EnvelopeSlack s = envelope_slack(kHip, u * dq, M);
    double gmin = kInf;
    LimitCondition which = LimitCondition::None;
    for (int m = 0; m < nc; ++m)
      if (conds[m](u) < gmin) {
        gmin = conds[m](u);
        which = conds[m].kind;
      }
    EXPECT_NEAR(gmin, s.torque, 1e-9 * (1 + std::abs(M))) << "trial " << t;
    if (std::abs(gmin - s.torque) < 1e-12 && std::abs(s.torque) > 1e-6) {
      // The motor line and the current limit are both pieces of Psi for dq > 0; the one below binds.
      EXPECT_EQ(which, s.torque_condition) << "trial " << t;
      ++named;
    }
  }
  EXPECT_GT(named, 10000);
}

TEST(EnvelopeRoots, ViolationBoundKnownAnswers) {
  EXPECT_DOUBLE_EQ(violation_bound(1.0, 1.0, 0.0), 1.0);         // u^2 = 1
  EXPECT_DOUBLE_EQ(violation_bound(2.0, 0.0, 4.0), 0.5);         // 4 u = 2
  EXPECT_DOUBLE_EQ(violation_bound(6.0, 1.0, 1.0), 2.0);         // u^2 + u = 6
  EXPECT_EQ(violation_bound(1.0, 0.0, 0.0), kInf);               // nothing closes the slack
  EXPECT_EQ(violation_bound(1.0, -1.0, 0.0), kInf);
  EXPECT_EQ(violation_bound(-1.0, 1.0, 0.0), 0.0);               // already violated
  EXPECT_EQ(violation_bound(0.0, 1.0, 1.0), 0.0);
}

// entry_bound is a lower bound: a torque M0 + K u^2 (or M0 - K u^2) leaves the envelope no
// earlier than it says, and not much later when it moves at the full rate.
TEST(EnvelopeRoots, EntryBoundIsALowerBoundOnTheFirstViolation) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int tight = 0;
  for (int t = 0; t < 4000; ++t) {
    const double M0 = 40.0 * U(rng), K = 30.0 * std::abs(U(rng)), dq = 1.5 * U(rng);
    if (!envelope_slack(kHip, 0.0, M0).ok()) continue;
    const double lb = entry_bound(kHip, dq, M0, K, K);
    for (const double sign : {1.0, -1.0}) {  // the torque moving up, or down, at the full rate
      auto slack = [&](double u) {
        return torque_slack(kHip, u * dq, M0 + sign * K * u * u);
      };
      double first = kInf;
      const double Umax = 10.0;
      for (int i = 1; i <= 20000; ++i) {
        const double u = Umax * i / 20000.0;
        if (slack(u) < 0.0) {
          first = u;
          break;
        }
      }
      EXPECT_LE(lb, first) << "trial " << t;
      if (first < kInf && lb > 0.999 * (first - Umax / 20000.0)) ++tight;
    }
  }
  EXPECT_GT(tight, 500);  // where the bound is attained, it is close to the truth
}

TEST(EnvelopeRoots, CertainlyPositiveOnlyWhenItIs) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int certified = 0;
  for (int t = 0; t < 5000; ++t) {
    const Condition g{2.0 + U(rng), U(rng), U(rng), U(rng), {U(rng), U(rng), U(rng)}, LimitCondition::None};
    const double Umax = 1.0 + std::abs(U(rng));
    if (!certainly_positive(g, Umax)) continue;
    ++certified;
    for (int i = 0; i <= 1000; ++i) ASSERT_GT(g(Umax * i / 1000.0), 0.0) << "trial " << t;
  }
  EXPECT_GT(certified, 1000);
}

}  // namespace
}  // namespace pw::detail
