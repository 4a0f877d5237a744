// sweep/quantile_transform (with job/distribution): the quantile functions against closed forms
// and Boost's distributions, the cut (truncated) distributions' quantiles, means and sds against
// numerical integration, the tails a sampled point reaches, Morris levels, and sampled sets
// (sweep/design_points) that follow their distributions: mean, sd and truncation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>

#include "job/distribution.hpp"
#include "sweep/design_points.hpp"
#include "sweep/quantile_transform.hpp"
#include "sweep/sampling.hpp"

namespace pw {
namespace {

BoundedParameter normal(double mean, double sd, double truncate = Distribution::kNone) {
  BoundedParameter p;
  p.key = "env.mu";
  p.distribution.kind = DistributionKind::Normal;
  p.distribution.mean = mean;
  p.distribution.sd = sd;
  p.distribution.truncate = truncate;
  p.lower = natural_lower(p.distribution);
  p.upper = natural_upper(p.distribution);
  return p;
}

BoundedParameter normal_cut(double mean, double sd, double lower, double upper) {
  BoundedParameter p = normal(mean, sd);
  p.lower = lower;
  p.upper = upper;
  p.distribution.cut_lower = std::isfinite(lower);
  p.distribution.cut_upper = std::isfinite(upper);
  return p;
}

BoundedParameter lognormal_median(double median, double log_sd) {
  BoundedParameter p;
  p.key = "mass.m";
  p.distribution.kind = DistributionKind::Lognormal;
  p.distribution.median = median;
  p.distribution.log_sd = log_sd;
  p.lower = natural_lower(p.distribution);
  p.upper = natural_upper(p.distribution);
  return p;
}

BoundedParameter triangular(double a, double c, double b) {
  BoundedParameter p;
  p.key = "robot.l2";
  p.distribution.kind = DistributionKind::Triangular;
  p.distribution.mode = c;
  p.lower = a;
  p.upper = b;
  return p;
}

// Mean and sd of the cut distribution by the midpoint rule on its quantile function (u in (0,1)).
std::pair<double, double> integrated_moments(const BoundedParameter& p, int n = 400000) {
  double m = 0, m2 = 0;
  for (int k = 0; k < n; ++k) {
    const double x = quantile_of(p, (k + 0.5) / n);
    m += x;
    m2 += x * x;
  }
  m /= n;
  return {m, std::sqrt(m2 / n - m * m)};
}

TEST(Distribution, UniformIsMapToBoundsBitForBit) {
  BoundedParameter p;
  p.key = "gait.s";
  p.lower = 0.06;
  p.upper = 0.48;
  const auto u = unit_points(SamplingMethod::Sobol, 1000, 1, 3);
  for (double x : u) EXPECT_EQ(quantile_of(p, x), map_to_bounds(x, 0.06, 0.48));
  EXPECT_DOUBLE_EQ(mean_of(p), 0.27);
  EXPECT_DOUBLE_EQ(sd_of(p), 0.42 / std::sqrt(12.0));
}

TEST(Distribution, NormalQuantileIsBoosts) {
  const BoundedParameter p = normal(0.15, 1e-3);
  const boost::math::normal N(0.15, 1e-3);
  for (double u : {1e-6, 0.01, 0.2, 0.5, 0.77, 0.999}) EXPECT_NEAR(quantile_of(p, u), boost::math::quantile(N, u), 1e-15) << u;
  EXPECT_EQ(quantile_of(p, 0.5), 0.15);
  // u = 0 or 1 on an uncut side: 8.3 sd out at most, never infinite.
  const double lo = quantile_of(p, 0.0), hi = quantile_of(p, 1.0);
  EXPECT_TRUE(std::isfinite(lo) && std::isfinite(hi));
  EXPECT_GT(lo, 0.15 - 8.3e-3);
  EXPECT_LT(lo, 0.15 - 8.2e-3);
  EXPECT_LT(hi, 0.15 + 8.3e-3);
  EXPECT_NEAR(quantile_of(p, 1 - 0x1p-53), hi, 1e-12);
  EXPECT_DOUBLE_EQ(mean_of(p), 0.15);
  EXPECT_NEAR(sd_of(p), 1e-3, 1e-18);
}

TEST(Distribution, TruncatedNormalQuantileMeanAndSd) {
  // Cut at 3 sd: F(x) = (Phi(z) - Phi(-3)) / (Phi(3) - Phi(-3)).
  const BoundedParameter p = normal(5.0, 5.0 * 0.05 / 3, 3);
  EXPECT_DOUBLE_EQ(p.lower, 5.0 - 0.25);
  EXPECT_DOUBLE_EQ(p.upper, 5.0 + 0.25);
  EXPECT_EQ(quantile_of(p, 0.0), p.lower);
  EXPECT_NEAR(quantile_of(p, 1.0), p.upper, 1e-15);
  const boost::math::normal Z;
  const double f3 = boost::math::cdf(Z, -3.0), mass = 1 - 2 * f3;
  for (double u : {0.001, 0.1, 0.5, 0.9, 0.999}) {
    const double x = quantile_of(p, u);
    EXPECT_NEAR((boost::math::cdf(Z, (x - 5.0) / p.distribution.sd) - f3) / mass, u, 1e-12) << u;
    EXPECT_NEAR(cdf_of(p, x), u, 1e-12) << u;
  }
  // Symmetric cut: the mean stays; the sd shrinks by sqrt(1 - 6 phi(3) / mass) (closed form).
  EXPECT_NEAR(mean_of(p), 5.0, 1e-15);
  const double shrink = std::sqrt(1 - 2 * 3 * boost::math::pdf(Z, 3.0) / mass);
  EXPECT_NEAR(sd_of(p), p.distribution.sd * shrink, 1e-15);
  EXPECT_NEAR(shrink, 0.98658, 1e-5);
  const auto [m, s] = integrated_moments(p);
  EXPECT_NEAR(m, mean_of(p), 1e-9);
  EXPECT_NEAR(s, sd_of(p), 1e-7 * sd_of(p) + 1e-12);
}

TEST(Distribution, OneSidedAndFarTailCuts) {
  // A cut in the upper tail (z from 2 to inf): computed from upper-tail probabilities.
  const BoundedParameter p = normal_cut(0.0, 1.0, 2.0, INFINITY);
  for (double u : {0.0, 0.3, 0.9, 0.999999}) {
    const double x = quantile_of(p, u);
    EXPECT_GE(x, 2.0);
    EXPECT_NEAR(cdf_of(p, x), u, 1e-9) << u;
  }
  EXPECT_LE(quantile_of(p, 1.0), 8.3);
  const auto [m, s] = integrated_moments(p);
  EXPECT_NEAR(mean_of(p), m, 1e-6);
  EXPECT_NEAR(sd_of(p), s, 1e-5);
  // Mills ratio: E[Z | Z > 2] = phi(2) / Q(2).
  const boost::math::normal Z;
  EXPECT_NEAR(mean_of(p), boost::math::pdf(Z, 2.0) / boost::math::cdf(boost::math::complement(Z, 2.0)), 1e-12);
  // An asymmetric finite cut.
  const BoundedParameter q = normal_cut(1.0, 0.1, 0.95, 1.3);
  const auto [mq, sq] = integrated_moments(q);
  EXPECT_NEAR(mean_of(q), mq, 1e-9);
  EXPECT_NEAR(sd_of(q), sq, 1e-8);
  EXPECT_GT(mean_of(q), 1.0);
}

TEST(Distribution, LognormalByMedianAndByMean) {
  const BoundedParameter p = lognormal_median(5.0, 0.05);
  const boost::math::lognormal L(std::log(5.0), 0.05);
  for (double u : {0.001, 0.25, 0.5, 0.75, 0.999}) EXPECT_NEAR(quantile_of(p, u), boost::math::quantile(L, u), 1e-13) << u;
  EXPECT_NEAR(mean_of(p), boost::math::mean(L), 1e-13);
  EXPECT_NEAR(sd_of(p), boost::math::standard_deviation(L), 1e-13);
  EXPECT_EQ(p.lower, 0.0);
  EXPECT_TRUE(std::isinf(p.upper));
  // Given by its own mean and sd: the same distribution as the median / log-sd it implies.
  BoundedParameter q = p;
  q.distribution.median = q.distribution.log_sd = Distribution::kNone;
  q.distribution.mean = 5.0;
  q.distribution.sd = 0.25;
  EXPECT_NEAR(mean_of(q), 5.0, 1e-13);
  EXPECT_NEAR(sd_of(q), 0.25, 1e-13);
  const double sigma = std::sqrt(std::log1p(0.0025));  // (sd / mean)^2 = 0.05^2
  EXPECT_NEAR(q.distribution.log_sigma(), sigma, 1e-16);
  EXPECT_NEAR(std::exp(q.distribution.log_mu()), 5.0 / std::sqrt(1.0025), 1e-14);
  // truncate = k cuts the log at +-k log_sd.
  BoundedParameter t = lognormal_median(2.0, 0.1);
  t.distribution.truncate = 2;
  t.lower = natural_lower(t.distribution);
  t.upper = natural_upper(t.distribution);
  EXPECT_NEAR(t.lower, 2.0 * std::exp(-0.2), 1e-15);
  EXPECT_NEAR(t.upper, 2.0 * std::exp(0.2), 1e-15);
  EXPECT_NEAR(quantile_of(t, 0.5), 2.0, 1e-15);
  const auto [m, s] = integrated_moments(t);
  EXPECT_NEAR(mean_of(t), m, 1e-9);
  EXPECT_NEAR(sd_of(t), s, 1e-8);
}

TEST(Distribution, TriangularQuantileClosedForm) {
  const BoundedParameter p = triangular(0.8, 1.0, 1.4);
  const double a = 0.8, c = 1.0, b = 1.4, Fc = (c - a) / (b - a);
  for (double u : {0.0, 0.1, Fc, 0.6, 0.95, 1.0}) {
    const double x = u <= Fc ? a + std::sqrt(u * (b - a) * (c - a)) : b - std::sqrt((1 - u) * (b - a) * (b - c));
    EXPECT_NEAR(quantile_of(p, u), x, 1e-14) << u;
  }
  EXPECT_NEAR(mean_of(p), (a + b + c) / 3, 1e-15);
  EXPECT_NEAR(sd_of(p), std::sqrt((a * a + b * b + c * c - a * b - a * c - b * c) / 18), 1e-15);
  // The mode at an end is allowed.
  const BoundedParameter e = triangular(0.0, 0.0, 1.0);
  EXPECT_NEAR(quantile_of(e, 0.75), 1 - std::sqrt(0.25), 1e-15);
}

TEST(Distribution, MorrisLevelsAreStratumCentresExceptForUniform) {
  BoundedParameter u;
  u.key = "gait.s";
  u.lower = 0;
  u.upper = 1;
  const BoundedParameter n = normal(0, 1);
  for (int k = 0; k < 4; ++k) {
    const double grid = k / 3.0;
    EXPECT_EQ(morris_level(u, grid, 4), grid);
    EXPECT_DOUBLE_EQ(morris_level(n, grid, 4), (k + 0.5) / 4);
    EXPECT_TRUE(std::isfinite(quantile_of(n, morris_level(n, grid, 4))));
  }
}

// A sampled set follows its distributions: every value inside the cut, and the sample mean and sd
// within a few standard errors of the cut distribution's (scrambled Sobol: far closer).
TEST(Distribution, SampledSetsFollowTheirDistributions) {
  const std::vector<BoundedParameter> params = {normal(0.15, 1e-3 / 3, 3), lognormal_median(5.0, 0.05),
                                                triangular(0.13, 0.2, 0.25), normal_cut(1.0, 0.1, 0.9, INFINITY)};
  for (const auto method : {SamplingMethod::Sobol, SamplingMethod::Lhs, SamplingMethod::Random}) {
    SCOPED_TRACE(std::string(word(method)));
    const std::uint64_t n = 16384;
    SweepSpec sw;
    sw.bounded = params;
    sw.sampling = SamplingSpec{method, n, 12, SobolScramble::Shift};
    const PointSet ps = sweep_points(sw, "job.toml");
    ASSERT_EQ(ps.size(), n);
    for (std::size_t j = 0; j < params.size(); ++j) {
      SCOPED_TRACE(params[j].key);
      std::vector<double> v(n);
      for (std::uint64_t i = 0; i < n; ++i) v[i] = ps.value(i, j);
      const double m = std::accumulate(v.begin(), v.end(), 0.0) / double(n);
      double s2 = 0;
      for (double x : v) s2 += (x - m) * (x - m);
      const double s = std::sqrt(s2 / double(n - 1));
      EXPECT_GE(*std::min_element(v.begin(), v.end()), params[j].lower);
      EXPECT_LE(*std::max_element(v.begin(), v.end()), params[j].upper);
      const double se = sd_of(params[j]) / std::sqrt(double(n));
      EXPECT_NEAR(m, mean_of(params[j]), 4 * se);
      EXPECT_NEAR(s, sd_of(params[j]), 0.03 * sd_of(params[j]));
      // The points' probability levels are their unit coordinates: F(x) = u.
      for (std::uint64_t i = 0; i < n; i += 997) EXPECT_NEAR(cdf_of(params[j], v[i]), ps.unit[i * params.size() + j], 1e-9);
    }
  }
  // A cut at 3 sd: the extreme points come within a stratum of the ends (n = 16384 strata).
  SweepSpec sw;
  sw.bounded = {normal(0.15, 1e-3 / 3, 3)};
  sw.sampling = SamplingSpec{SamplingMethod::Lhs, 16384, 4, SobolScramble::Shift};
  const PointSet ps = sweep_points(sw, "job.toml");
  EXPECT_LT(*std::min_element(ps.values.begin(), ps.values.end()), 0.149 + 5e-5);
  EXPECT_GT(*std::max_element(ps.values.begin(), ps.values.end()), 0.151 - 5e-5);
}

}  // namespace
}  // namespace pw
