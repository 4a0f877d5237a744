// sweep/sensitivity: known answers. Sobol indices of the Ishigami function (a = 7, b = 0.1) and
// the Sobol G-function inside their bootstrap intervals; Morris effects of functions whose
// elementary effects are known exactly; the Saltelli design's structure; NaN outputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <numeric>

#include <boost/math/distributions/normal.hpp>

#include "sweep/design_points.hpp"
#include "sweep/sampling.hpp"
#include "sweep/sensitivity.hpp"

namespace pw {
namespace {

constexpr double kPi = std::numbers::pi;

// Evaluates f at every row (in [0,1)^d) of a design.
template <class F>
std::vector<double> evaluate(const std::vector<double>& x, std::size_t d, F f) {
  std::vector<double> y(x.size() / d);
  for (std::size_t r = 0; r < y.size(); ++r) y[r] = f(&x[r * d]);
  return y;
}

double ishigami(const double* u) {  // inputs uniform on [-pi, pi]
  const double a = 7, b = 0.1;
  const double x1 = -kPi + 2 * kPi * u[0], x2 = -kPi + 2 * kPi * u[1], x3 = -kPi + 2 * kPi * u[2];
  return std::sin(x1) + a * std::sin(x2) * std::sin(x2) + b * std::pow(x3, 4) * std::sin(x1);
}

// Analytical indices of Ishigami (Saltelli et al. 2008, sec. 4.9; Sobol' & Levitan 1999).
struct Exact {
  std::vector<double> S1, ST;
};
Exact ishigami_exact() {
  const double a = 7, b = 0.1, p4 = std::pow(kPi, 4), p8 = std::pow(kPi, 8);
  const double V1 = 0.5 * std::pow(1 + b * p4 / 5, 2), V2 = a * a / 8, V13 = b * b * p8 * (1.0 / 18 - 1.0 / 50);
  const double V = V1 + V2 + V13;
  return {{V1 / V, V2 / V, 0.0}, {(V1 + V13) / V, V2 / V, V13 / V}};
}

const double kGa[] = {0, 1, 4.5, 9, 99, 99, 99, 99};  // Saltelli et al. 2010's G-function a_i
double g_function(const double* u) {
  double g = 1;
  for (std::size_t i = 0; i < 8; ++i) g *= (std::abs(4 * u[i] - 2) + kGa[i]) / (1 + kGa[i]);
  return g;
}
Exact g_exact() {
  std::vector<double> Vi(8);
  double prod = 1;
  for (std::size_t i = 0; i < 8; ++i) {
    Vi[i] = 1.0 / (3 * (1 + kGa[i]) * (1 + kGa[i]));
    prod *= 1 + Vi[i];
  }
  const double V = prod - 1;
  Exact e;
  for (std::size_t i = 0; i < 8; ++i) {
    e.S1.push_back(Vi[i] / V);
    e.ST.push_back(Vi[i] * prod / (1 + Vi[i]) / V);
  }
  return e;
}

TEST(Sensitivity, IshigamiExactValuesAreTheIssues) {
  const Exact e = ishigami_exact();
  const double S1[] = {0.314, 0.442, 0}, ST[] = {0.558, 0.442, 0.244};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(e.S1[std::size_t(i)], S1[i], 6e-4);
    EXPECT_NEAR(e.ST[std::size_t(i)], ST[i], 6e-4);
  }
}

TEST(Sensitivity, SaltelliDesignBlocks) {
  const std::size_t d = 3;
  const auto x = saltelli_design(16, d, 1);
  ASSERT_EQ(x.size(), 16 * (d + 2) * d);
  for (std::size_t j = 0; j < 16; ++j) {
    const double* A = &x[j * (d + 2) * d];
    const double* B = A + (d + 1) * d;
    for (std::size_t i = 0; i < d; ++i) {
      const double* AB = A + (1 + i) * d;
      for (std::size_t k = 0; k < d; ++k) EXPECT_EQ(AB[k], k == i ? B[k] : A[k]);
      EXPECT_NE(A[i], B[i]);
    }
  }
}

// n = 8192 base samples (8192 (d + 2) evaluations), 1000 bootstrap resamples, 95 % intervals.
TEST(Sensitivity, IshigamiInsideIntervals) {
  const std::size_t d = 3;
  const std::uint64_t n = 8192;
  const auto x = saltelli_design(n, d, 2024);
  const auto y = evaluate(x, d, ishigami);
  const SobolIndices s = sobol_indices(y, d, 1000, 11);
  const Exact e = ishigami_exact();
  EXPECT_EQ(s.used, n);
  for (std::size_t i = 0; i < d; ++i)
    std::printf("x%zu: S1 %.4f +- %.4f (exact %.4f), ST %.4f +- %.4f (exact %.4f)\n", i + 1, s.S1[i], s.S1_conf[i],
                e.S1[i], s.ST[i], s.ST_conf[i], e.ST[i]);
  for (std::size_t i = 0; i < d; ++i) {
    SCOPED_TRACE(i);
    EXPECT_GT(s.S1_conf[i], 0);
    EXPECT_LT(s.S1_conf[i], 0.05);
    EXPECT_LT(s.ST_conf[i], 0.05);
    EXPECT_LE(std::abs(s.S1[i] - e.S1[i]), s.S1_conf[i]);
    EXPECT_LE(std::abs(s.ST[i] - e.ST[i]), s.ST_conf[i]);
    // Quasi-Monte Carlo converges faster than the bootstrap's interval says.
    EXPECT_NEAR(s.S1[i], e.S1[i], 0.005);
    EXPECT_NEAR(s.ST[i], e.ST[i], 0.005);
  }
  // The estimator is Saltelli 2010's on the centred output, not its 2002 form: recompute S1_1.
  double num = 0, mean = 0, var = 0;
  for (std::size_t j = 0; j < n; ++j) mean += y[j * 5] + y[j * 5 + 4];
  mean /= 2.0 * double(n);
  for (std::size_t j = 0; j < n; ++j) var += std::pow(y[j * 5] - mean, 2) + std::pow(y[j * 5 + 4] - mean, 2);
  var /= 2.0 * double(n);
  for (std::size_t j = 0; j < n; ++j) num += (y[j * 5 + 4] - mean) * (y[j * 5 + 1] - y[j * 5]);
  EXPECT_DOUBLE_EQ(s.S1[0], num / double(n) / var);
}

// G-function with a = (0, 1, 4.5, 9, 99, 99, 99, 99), n = 8192.
TEST(Sensitivity, GFunctionInsideIntervals) {
  const std::size_t d = 8;
  const std::uint64_t n = 8192;
  const auto x = saltelli_design(n, d, 5);
  const auto y = evaluate(x, d, g_function);
  const SobolIndices s = sobol_indices(y, d, 500, 3);
  const Exact e = g_exact();
  for (std::size_t i = 0; i < d; ++i) {
    SCOPED_TRACE(i);
    EXPECT_LE(std::abs(s.S1[i] - e.S1[i]), std::max(s.S1_conf[i], 1e-3));
    EXPECT_LE(std::abs(s.ST[i] - e.ST[i]), std::max(s.ST_conf[i], 1e-3));
  }
  EXPECT_GT(s.S1[0], 0.7);  // x1 dominates
  EXPECT_LT(s.ST[7], 0.001);
}

TEST(Sensitivity, BootstrapIsSeededAndIntervalsShrinkWithN) {
  const std::size_t d = 3;
  auto run = [&](std::uint64_t n, std::uint64_t seed) {
    const auto x = saltelli_design(n, d, 1);
    return sobol_indices(evaluate(x, d, ishigami), d, 200, seed);
  };
  const auto a = run(1024, 4), b = run(1024, 4), c = run(1024, 5), big = run(16384, 4);
  EXPECT_EQ(a.S1_conf, b.S1_conf);
  EXPECT_NE(a.S1_conf, c.S1_conf);
  EXPECT_EQ(a.S1, c.S1);  // the seed moves the intervals only
  for (std::size_t i = 0; i < d; ++i) EXPECT_LT(big.S1_conf[i], 0.5 * a.S1_conf[i]);
}

TEST(Sensitivity, NaNBlocksAreLeftOut) {
  const std::size_t d = 3;
  const auto x = saltelli_design(512, d, 1);
  auto y = evaluate(x, d, ishigami);
  const auto full = sobol_indices(y, d, 0, 1);
  y[3] = std::nan("");  // block 0 (row A_B^3)
  y[5 * 7] = std::nan("");  // block 7
  const auto part = sobol_indices(y, d, 0, 1);
  EXPECT_EQ(part.used, 510u);
  EXPECT_NE(part.S1[0], full.S1[0]);
  EXPECT_NEAR(part.S1[0], full.S1[0], 0.05);
  std::vector<double> constant(5 * 10, 1.0);
  EXPECT_THROW(sobol_indices(constant, d, 0, 1), std::invalid_argument);
}

TEST(Sensitivity, MorrisDesignMovesOneCoordinateByDelta) {
  const std::size_t d = 5;
  const int p = 4;
  const auto x = morris_design(50, d, p, 3);
  const double delta = p / (2.0 * (p - 1));
  for (std::size_t t = 0; t < 50; ++t) {
    std::vector<int> moved(d, 0);
    for (std::size_t k = 0; k < d; ++k) {
      const double* a = &x[(t * (d + 1) + k) * d];
      const double* b = a + d;
      int changed = 0;
      for (std::size_t i = 0; i < d; ++i) {
        EXPECT_GE(a[i], 0.0);
        EXPECT_LE(a[i], 1.0);
        const double lv = a[i] * (p - 1);
        EXPECT_NEAR(lv, std::round(lv), 1e-12);  // on the grid
        if (a[i] != b[i]) {
          ++changed;
          ++moved[i];
          EXPECT_NEAR(std::abs(b[i] - a[i]), delta, 1e-15);
        }
      }
      EXPECT_EQ(changed, 1);
    }
    for (int m : moved) EXPECT_EQ(m, 1);  // each input moved once per trajectory
  }
}

TEST(Sensitivity, MorrisKnownEffects) {
  const std::size_t d = 4;
  const auto x = morris_design(40, d, 4, 9);
  // Linear: EE_i = c_i exactly, sigma 0.
  const double c[] = {3.0, -2.0, 0.0, 0.5};
  const auto y = evaluate(x, d, [&](const double* u) { return c[0] * u[0] + c[1] * u[1] + c[2] * u[2] + c[3] * u[3]; });
  const MorrisIndices m = morris_indices(x, y, d, 100, 1);
  for (std::size_t i = 0; i < d; ++i) {
    EXPECT_NEAR(m.mu[i], c[i], 1e-12);
    EXPECT_NEAR(m.mu_star[i], std::abs(c[i]), 1e-12);
    EXPECT_NEAR(m.sigma[i], 0.0, 1e-12);
    EXPECT_EQ(m.effects[i], 40u);
  }
  // f = (u0 - 1/2)^2 on levels {0, 1/3, 2/3, 1} with Delta = 2/3: steps 0 <-> 2/3 and 1/3 <-> 1
  // give |EE| = |(2/3)^2 - 1/3 ... |: both |EE| = 1/3 exactly, mu = 0 on average by symmetry.
  const auto q = evaluate(x, d, [](const double* u) { return (u[0] - 0.5) * (u[0] - 0.5); });
  const MorrisIndices mq = morris_indices(x, q, d, 100, 1);
  EXPECT_NEAR(mq.mu_star[0], 1.0 / 3, 1e-12);
  EXPECT_GT(mq.sigma[0], 0.1);
  EXPECT_NEAR(mq.mu_star[1], 0.0, 1e-15);
}

TEST(Sensitivity, MorrisIshigamiRanksX1FirstAndX3AboveZero) {
  const std::size_t d = 3;
  const auto x = morris_design(200, d, 4, 17);
  const MorrisIndices m = morris_indices(x, evaluate(x, d, ishigami), d, 200, 2);
  EXPECT_GT(m.mu_star[2], 0.5);  // x3 acts only through its interaction with x1: mu* > 0, mu ~ 0
  EXPECT_GT(m.sigma[2], m.mu_star[2] * 0.5);
  for (std::size_t i = 0; i < d; ++i) EXPECT_GT(m.mu_star_conf[i], 0);
}

// The centred estimator holds for any mean: Ishigami shifted by 10^6 gives Ishigami's indices
// (the uncentred f(B) (f(A_B) - f(A)) multiplies the difference's noise by 10^6).
TEST(Sensitivity, IshigamiShiftedByAMillionKeepsItsIndices) {
  const std::size_t d = 3;
  const std::uint64_t n = 8192;
  const auto x = saltelli_design(n, d, 1);
  const auto y = evaluate(x, d, [](const double* u) { return 1e6 + ishigami(u); });
  const SobolIndices s = sobol_indices(y, d, 500, 7);
  const SobolIndices plain = sobol_indices(evaluate(x, d, ishigami), d, 500, 7);
  const Exact e = ishigami_exact();
  for (std::size_t i = 0; i < d; ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(s.S1[i], e.S1[i], 0.01);
    EXPECT_NEAR(s.ST[i], e.ST[i], 0.01);
    EXPECT_LE(std::abs(s.S1[i] - e.S1[i]), s.S1_conf[i]);
    EXPECT_LT(s.S1_conf[i], 0.05);
    // Shifting changes the indices only by rounding (differences of values near 10^6).
    EXPECT_NEAR(s.S1[i], plain.S1[i], 1e-6);
    EXPECT_NEAR(s.ST[i], plain.ST[i], 1e-6);
  }
}

// A nearly constant output (0.26 + 10^-5 g: the variance 10^-10 of the mean squared, as V_exact
// near an optimum) against its variance decomposition on a fine grid (100^3 midpoints):
// S1_i = Var(E(f | x_i)) / Var f, ST_i = E(Var(f | x_~i)) / Var f.
TEST(Sensitivity, NearlyConstantOutputAgreesWithAFineGridDecomposition) {
  auto g = [](double a, double b, double c) { return std::sin(2 * kPi * a) + 0.7 * b * b + 1.5 * a * c; };
  auto f = [&](const double* u) { return 0.26 + 1e-5 * g(u[0], u[1], u[2]); };
  const int G = 100;
  std::vector<double> grid(std::size_t(G) * G * G);  // (G, G, G), i fastest last
  auto at = [&](int i, int j, int k) -> double& { return grid[(std::size_t(i) * G + std::size_t(j)) * G + std::size_t(k)]; };
  for (int i = 0; i < G; ++i)
    for (int j = 0; j < G; ++j)
      for (int k = 0; k < G; ++k) at(i, j, k) = 1e-5 * g((i + 0.5) / G, (j + 0.5) / G, (k + 0.5) / G);  // centred below
  const double mean = std::accumulate(grid.begin(), grid.end(), 0.0) / double(grid.size());
  double var = 0;
  for (double& v : grid) var += (v - mean) * (v - mean);
  var /= double(grid.size());
  std::vector<double> S1(3), ST(3);
  for (int dim = 0; dim < 3; ++dim) {
    // Var of the conditional means over x_dim; mean over the others of Var over x_dim.
    std::vector<double> cond(G, 0.0);
    double within = 0;
    for (int a = 0; a < G; ++a)
      for (int b = 0; b < G; ++b) {
        double m = 0, m2 = 0;
        for (int c = 0; c < G; ++c) {
          const int idx[3] = {dim == 0 ? c : a, dim == 1 ? c : (dim == 0 ? a : b), dim == 2 ? c : b};
          const double v = at(idx[0], idx[1], idx[2]) - mean;
          cond[std::size_t(c)] += v;
          m += v;
          m2 += v * v;
        }
        within += m2 / G - (m / G) * (m / G);
      }
    double vc = 0;
    for (double c : cond) vc += (c / (G * G)) * (c / (G * G));
    S1[std::size_t(dim)] = vc / G / var;
    ST[std::size_t(dim)] = within / (G * G) / var;
  }
  EXPECT_GT(S1[0], 0.5);  // sin dominates
  EXPECT_GT(ST[2] - S1[2], 0.02);  // x3 through its interaction with x1
  const std::size_t d = 3;
  const auto x = saltelli_design(4096, d, 3);
  const auto y = evaluate(x, d, f);
  const SobolIndices s = sobol_indices(y, d, 300, 2);
  double plain_err = 0;  // what the uncentred estimator gives, for the message
  {
    double m = 0, v = 0, num = 0;
    const std::size_t nb = y.size() / (d + 2);
    for (std::size_t j = 0; j < nb; ++j) m += y[j * 5] + y[j * 5 + 4];
    m /= 2.0 * double(nb);
    for (std::size_t j = 0; j < nb; ++j) v += std::pow(y[j * 5] - m, 2) + std::pow(y[j * 5 + 4] - m, 2);
    v /= 2.0 * double(nb);
    for (std::size_t j = 0; j < nb; ++j) num += y[j * 5 + 4] * (y[j * 5 + 1] - y[j * 5]);
    plain_err = std::abs(num / double(nb) / v - S1[0]);
  }
  for (std::size_t i = 0; i < d; ++i) {
    std::printf("x%zu: S1 %.4f +- %.4f (grid %.4f), ST %.4f +- %.4f (grid %.4f)\n", i + 1, s.S1[i], s.S1_conf[i], S1[i],
                s.ST[i], s.ST_conf[i], ST[i]);
    EXPECT_NEAR(s.S1[i], S1[i], 0.06) << i;
    EXPECT_NEAR(s.ST[i], ST[i], 0.06) << i;
  }
  std::printf("uncentred estimator's S1 of x1 is off by %.3g\n", plain_err);
  EXPECT_GT(plain_err, 0.06);  // the old estimator fails this test
}

// A closed form under normal inputs: y = sum a_i x_i, x_i ~ N(mu_i, s_i): S1_i = ST_i =
// a_i^2 s_i^2 / sum_k a_k^2 s_k^2. The Saltelli points mapped onto the normals by their quantiles.
TEST(Sensitivity, LinearModelOfNormalInputsHasItsClosedForm) {
  const double a[] = {1.0, -3.0, 0.5, 2.0}, mu[] = {100.0, 5.0, -1.0, 0.0}, s[] = {0.2, 0.1, 1.0, 0.05};
  const std::size_t d = 4;
  std::vector<BoundedParameter> params(d);
  double total = 0;
  for (std::size_t i = 0; i < d; ++i) {
    params[i].key = "env.mu";
    params[i].distribution.kind = DistributionKind::Normal;
    params[i].distribution.mean = mu[i];
    params[i].distribution.sd = s[i];
    params[i].lower = -INFINITY;
    params[i].upper = INFINITY;
    total += a[i] * a[i] * s[i] * s[i];
  }
  const PointSet ps = points_in_bounds(params, saltelli_design(8192, d, 4));
  std::vector<double> y(ps.size());
  for (std::uint64_t r = 0; r < ps.size(); ++r)
    for (std::size_t i = 0; i < d; ++i) y[r] += a[i] * ps.value(r, i);
  const SobolIndices si = sobol_indices(y, d, 300, 1);
  for (std::size_t i = 0; i < d; ++i) {
    const double exact = a[i] * a[i] * s[i] * s[i] / total;
    std::printf("x%zu: S1 %.4f +- %.4f, ST %.4f +- %.4f, exact %.4f\n", i + 1, si.S1[i], si.S1_conf[i], si.ST[i],
                si.ST_conf[i], exact);
    EXPECT_NEAR(si.S1[i], exact, 0.01) << i;
    EXPECT_NEAR(si.ST[i], exact, 0.01) << i;
  }
  // Morris on the same inputs (levels at equal-probability strata): mu* ranks them as a_i s_i.
  const int p = 4;
  const std::vector<double> grid = morris_design(400, d, p, 6);
  const PointSet pm = points_in_bounds(params, grid, p);
  std::vector<double> ym(pm.size());
  for (std::uint64_t r = 0; r < pm.size(); ++r)
    for (std::size_t i = 0; i < d; ++i) ym[r] += a[i] * pm.value(r, i);
  const MorrisIndices m = morris_indices(pm.unit, ym, d, 0, 1);
  // Each effect is a_i times the quantile step of a standard normal between stratum centres.
  for (std::size_t i = 0; i < d; ++i) {
    const double z1 = boost::math::quantile(boost::math::normal(), 0.125), z3 = boost::math::quantile(boost::math::normal(), 0.625);
    const double step = (z3 - z1) * s[i] / (p / (2.0 * (p - 1)));  // levels 0 <-> 2 and 1 <-> 3 alike by symmetry
    EXPECT_NEAR(m.mu_star[i], std::abs(a[i]) * step, 1e-9 * std::abs(a[i]) * step + 1e-12) << i;
  }
}

TEST(Sensitivity, NormalHalfWidth) {
  EXPECT_NEAR(normal_half_width(0.95), 1.959963984540054, 1e-12);
  EXPECT_NEAR(normal_half_width(0.6826894921370859), 1.0, 1e-9);
}

}  // namespace
}  // namespace pw
