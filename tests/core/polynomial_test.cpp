// Real roots of a polynomial of degree <= 4 on an interval (core/polynomial.cpp): known answers,
// double and clustered roots, near-degenerate leading coefficients, no root in range, and
// consistency with two independent computations (the eigenvalues of the companion matrix,
// Eigen's PolynomialSolver, and the sign changes on a dense grid).
#include "core/polynomial.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/Polynomials>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace pw {
namespace {

// Coefficients (low order first) of a (x - r0)(x - r1)... with the given roots.
std::vector<double> from_roots(double a, const std::vector<double>& roots) {
  std::vector<double> c{a};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t k = 0; k < c.size(); ++k) {
      next[k + 1] += c[k];
      next[k] -= r * c[k];
    }
    c = next;
  }
  return c;
}

std::vector<double> roots_in(const std::vector<double>& c, double lo, double hi) {
  double r[4];
  const int n = real_roots_in(c.data(), int(c.size()) - 1, lo, hi, r);
  return {r, r + n};
}

TEST(Polynomial, ValueIsHorner) {
  const double c[5] = {1, -2, 3, -4, 5};
  EXPECT_EQ(polynomial_value(c, 4, 0.0), 1.0);
  EXPECT_EQ(polynomial_value(c, 4, 1.0), 3.0);
  EXPECT_EQ(polynomial_value(c, 4, 2.0), 1 - 4 + 12 - 32 + 80);
  EXPECT_EQ(polynomial_value(c, 0, 7.0), 1.0);
}

TEST(Polynomial, KnownSimpleRootsOfEveryDegree) {
  const std::vector<double> all{0.1, 0.35, 0.6, 0.85};
  for (int degree = 1; degree <= 4; ++degree) {
    const std::vector<double> want(all.begin(), all.begin() + degree);
    for (double a : {1.0, -3.0, 1e-8, 1e8}) {
      const auto got = roots_in(from_roots(a, want), 0.0, 1.0);
      ASSERT_EQ(got.size(), want.size()) << "degree " << degree << " a " << a;
      for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-14) << degree;
    }
  }
}

TEST(Polynomial, RootsOnTheEndsAndOnlyInsideTheInterval) {
  // (x - 0.25)(x - 0.5)(x - 2): on [0.25, 1] the end 0.25 and 0.5; 2 lies outside.
  const auto c = from_roots(1.0, {0.25, 0.5, 2.0});
  const auto got = roots_in(c, 0.25, 1.0);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], 0.25);
  EXPECT_NEAR(got[1], 0.5, 1e-15);
  EXPECT_EQ(roots_in(c, 0.6, 1.9).size(), 0u);
  EXPECT_EQ(roots_in(c, 1.0, 0.0).size(), 0u);  // an empty interval
}

TEST(Polynomial, NoRealRootInRange) {
  EXPECT_EQ(roots_in({1.0, 0.0, 1.0}, -10.0, 10.0).size(), 0u);                 // x^2 + 1
  EXPECT_EQ(roots_in({2.0, 0.0, 1.0, 0.0, 1.0}, -10.0, 10.0).size(), 0u);       // x^4 + x^2 + 2
  EXPECT_EQ(roots_in(from_roots(1.0, {2.0, 3.0}), 0.0, 1.0).size(), 0u);
  EXPECT_EQ(roots_in({0.0, 0.0, 0.0}, 0.0, 1.0).size(), 0u);                    // p = 0: nothing to report
  EXPECT_EQ(roots_in({5.0, 0.0, 0.0, 0.0, 0.0}, 0.0, 1.0).size(), 0u);          // a constant
}

// A double root where p touches 0 without changing sign: the solver's promise is every sign
// change; a touching root may be listed (p exactly 0 at a critical point) or not.
TEST(Polynomial, DoubleRoots) {
  auto got = roots_in(from_roots(1.0, {0.5, 0.5, 0.25}), 0.0, 1.0);
  ASSERT_GE(got.size(), 1u);
  EXPECT_NEAR(got[0], 0.25, 1e-15);
  for (std::size_t i = 1; i < got.size(); ++i) EXPECT_NEAR(got[i], 0.5, 1e-7);
  // (x - 0.3)^2 (x - 0.7)^2 + 1e-12: no real root at all; 1e-12 below: four, two near each.
  auto c = from_roots(1.0, {0.3, 0.3, 0.7, 0.7});
  c[0] += 1e-12;
  EXPECT_EQ(roots_in(c, 0.0, 1.0).size(), 0u);
  c[0] -= 2e-12;
  got = roots_in(c, 0.0, 1.0);
  ASSERT_EQ(got.size(), 4u);
  const double h = 1e-6 / 0.4;  // p ~ 0.16 (x - 0.3)^2 - 1e-12 near 0.3
  EXPECT_NEAR(got[0], 0.3 - h, 1e-9);
  EXPECT_NEAR(got[1], 0.3 + h, 1e-9);
  EXPECT_NEAR(got[2], 0.7 - h, 1e-9);
  EXPECT_NEAR(got[3], 0.7 + h, 1e-9);
}

// Two roots 1e-6 apart are both found (the critical point between them separates them).
TEST(Polynomial, ClusteredRootsAreSeparated) {
  const auto got = roots_in(from_roots(1.0, {0.4, 0.4 + 1e-6, 0.8}), 0.0, 1.0);
  ASSERT_EQ(got.size(), 3u);
  EXPECT_NEAR(got[0], 0.4, 1e-9);
  EXPECT_NEAR(got[1], 0.4 + 1e-6, 1e-9);
  EXPECT_NEAR(got[2], 0.8, 1e-14);
  EXPECT_LT(got[0], got[1]);
}

// Leading coefficients negligible on the interval are trimmed; ones that matter there are kept.
TEST(Polynomial, NearDegenerateLeadingCoefficients) {
  // x - 0.5 + 1e-20 x^4 on [0, 1]: the linear root.
  auto got = roots_in({-0.5, 1.0, 0.0, 0.0, 1e-20}, 0.0, 1.0);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_NEAR(got[0], 0.5, 1e-15);
  // The same term on [-1e7, 1], where it reaches 1e8: kept, and with it the root near
  // -(cbrt(1e20) + 1/6) (1e-20 x^4 = 0.5 - x).
  got = roots_in({-0.5, 1.0, 0.0, 0.0, 1e-20}, -1e7, 1.0);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_NEAR(got[0], -(std::cbrt(1e20) + 1.0 / 6.0), 1e-4);
  EXPECT_NEAR(got[1], 0.5, 1e-15);
  // A leading coefficient of 1e-300 (a quartic that is a quadratic in all but name).
  got = roots_in({0.06, -0.5, 1.0, 0.0, 1e-300}, 0.0, 1.0);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_NEAR(got[0], 0.2, 1e-15);
  EXPECT_NEAR(got[1], 0.3, 1e-15);
}

// Independent computation 1: the companion matrix's eigenvalues (Eigen), on random polynomials
// with well separated roots, some outside [0, 1], some complex pairs.
TEST(Polynomial, AgreesWithTheCompanionMatrix) {
  std::mt19937 rng(20261218);  // the seed, for a failure's report
  std::uniform_real_distribution<double> U(-0.5, 1.5);
  int compared = 0;
  for (int t = 0; t < 3000; ++t) {
    const int degree = 1 + t % 4;
    std::vector<double> c(std::size_t(degree) + 1);
    for (double& x : c) x = U(rng);
    if (std::abs(c[std::size_t(degree)]) < 0.05) continue;
    Eigen::VectorXd coeffs(degree + 1);
    for (int k = 0; k <= degree; ++k) coeffs[k] = c[std::size_t(k)];
    std::vector<double> want;
    if (degree == 1) {
      want.push_back(-c[0] / c[1]);
    } else {
      Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(coeffs);
      for (int i = 0; i < solver.roots().size(); ++i)
        if (std::abs(solver.roots()[i].imag()) < 1e-9) want.push_back(solver.roots()[i].real());
    }
    std::vector<double> inside;
    bool ambiguous = false;  // a root near an end or two close together: skip
    std::sort(want.begin(), want.end());
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (std::abs(want[i]) < 1e-6 || std::abs(want[i] - 1.0) < 1e-6) ambiguous = true;
      if (i > 0 && want[i] - want[i - 1] < 1e-4) ambiguous = true;
      if (want[i] > 0.0 && want[i] < 1.0) inside.push_back(want[i]);
    }
    if (ambiguous) continue;
    const auto got = roots_in(c, 0.0, 1.0);
    ASSERT_EQ(got.size(), inside.size()) << "trial " << t;
    for (std::size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], inside[i], 1e-9) << "trial " << t;
    ++compared;
  }
  EXPECT_GT(compared, 2000);
}

// Independent computation 2: every sign change on a dense grid lies within a grid cell of a
// reported root, and every reported root is a sign change or a zero of p.
TEST(Polynomial, FindsEverySignChangeOfADenseGrid) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> root(-0.2, 1.2), a(-2.0, 2.0);
  const int M = 20000;
  for (int t = 0; t < 400; ++t) {
    std::vector<double> rs;
    for (int k = 0; k < 4; ++k) rs.push_back(root(rng));
    const auto c = from_roots(a(rng), rs);
    const auto got = roots_in(c, 0.0, 1.0);
    auto p = [&](double x) { return polynomial_value(c.data(), 4, x); };
    for (int i = 0; i < M; ++i) {
      const double x0 = double(i) / M, x1 = double(i + 1) / M;
      if ((p(x0) < 0.0) == (p(x1) < 0.0)) continue;
      const bool near = std::any_of(got.begin(), got.end(), [&](double r) { return r >= x0 - 1e-12 && r <= x1 + 1e-12; });
      EXPECT_TRUE(near) << "trial " << t << " change in [" << x0 << ", " << x1 << "]";
    }
    for (double r : got) {
      const double h = 1e-9;
      EXPECT_TRUE(p(r) == 0.0 || (p(std::max(0.0, r - h)) < 0.0) != (p(std::min(1.0, r + h)) < 0.0) ||
                  std::abs(p(r)) < 1e-12)
          << "trial " << t << " root " << r;
    }
  }
}

// refine_root shrinks a bracket to within 4 ulps and returns the end on lo's side.
TEST(Polynomial, RefineRootShrinksTheBracketToAFewUlps) {
  const double eps = std::numeric_limits<double>::epsilon();
  auto f = [](double x) { return x * x - 2.0; };
  const double r = refine_root(f, 1.0, 2.0, f(1.0), f(2.0));
  EXPECT_LT(f(r), 0.0);
  EXPECT_LE(std::sqrt(2.0) - r, 4 * eps * 2.0);
  // The class of lo is kept whichever sign it has, and a step function converges as bisection.
  auto g = [](double x) { return x < 0.3 ? 1.0 : -1.0; };
  const double s = refine_root(g, 0.0, 1.0, 1.0, -1.0);
  EXPECT_LT(s, 0.3);
  EXPECT_LE(0.3 - s, 4 * eps * 0.3);
  auto h = [](double x) { return 0.7 - x; };  // lo's class "f >= 0"
  const double t = refine_root(h, 0.0, 1.0, h(0.0), h(1.0));
  EXPECT_GE(h(t), 0.0);
  EXPECT_LE(0.7 - t, 4 * eps * 0.7);
}

}  // namespace
}  // namespace pw
