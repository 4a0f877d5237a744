// sweep/uncertainty: known answers. Wilson's interval against its closed form and published
// values; type-7 quantiles as numpy gives them; the exact bootstrap interval of a quantile
// against a resampling bootstrap and its coverage over many replicates; mean and sd intervals;
// a propagation through the quantile transform with a closed form (a linear model of normal
// inputs is normal); and the input the failing designs share found by its KS distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include <boost/math/distributions/normal.hpp>

#include "sweep/design_points.hpp"
#include "sweep/quantile_transform.hpp"
#include "sweep/sampling.hpp"
#include "sweep/uncertainty.hpp"

namespace pw {
namespace {

std::vector<double> normal_sample(std::uint64_t n, std::uint64_t seed, double mean = 0, double sd = 1) {
  const boost::math::normal N(mean, sd);
  std::vector<double> v(n);
  for (std::uint64_t i = 0; i < n; ++i) v[i] = boost::math::quantile(N, std::max(counter_uniform(seed, 1, i), 1e-300));
  return v;
}

TEST(Uncertainty, WilsonInterval) {
  // Newcombe 1998, Table I: 81 of 263 gives 0.2553 .. 0.3662; 0 of 10 gives 0 .. 0.2775.
  const Estimate a = wilson(81, 263, 0.95);
  EXPECT_NEAR(a.value, 81.0 / 263, 1e-15);
  EXPECT_NEAR(a.lower, 0.2553, 5e-5);
  EXPECT_NEAR(a.upper, 0.3662, 5e-5);
  const Estimate z = wilson(0, 10, 0.95);
  EXPECT_EQ(z.lower, 0.0);
  EXPECT_NEAR(z.upper, 0.2775, 5e-5);
  const Estimate all = wilson(10, 10, 0.95);
  EXPECT_EQ(all.upper, 1.0);
  EXPECT_NEAR(all.lower, 1 - 0.2775, 5e-5);
  EXPECT_TRUE(std::isnan(wilson(0, 0, 0.95).value));
}

TEST(Uncertainty, Type7QuantilesAsNumpy) {
  const std::vector<double> s = {1, 2, 3, 4, 10};
  // numpy.quantile([1, 2, 3, 4, 10], [0, 0.1, 0.25, 0.5, 0.9, 1]) = 1, 1.4, 2, 3, 7.6, 10
  EXPECT_DOUBLE_EQ(sample_quantile(s, 0.0), 1);
  EXPECT_DOUBLE_EQ(sample_quantile(s, 0.1), 1.4);
  EXPECT_DOUBLE_EQ(sample_quantile(s, 0.25), 2);
  EXPECT_DOUBLE_EQ(sample_quantile(s, 0.5), 3);
  EXPECT_DOUBLE_EQ(sample_quantile(s, 0.9), 7.6);
  EXPECT_DOUBLE_EQ(sample_quantile(s, 1.0), 10);
}

// The exact interval is the limit of the resampling bootstrap's percentile interval.
TEST(Uncertainty, QuantileIntervalIsTheBootstrapsLimit) {
  auto v = normal_sample(2000, 5);
  std::sort(v.begin(), v.end());
  for (double p : {0.05, 0.5, 0.9}) {
    SCOPED_TRACE(p);
    const Estimate e = quantile_estimate(v, p, 0.95);
    EXPECT_LT(e.lower, e.value);
    EXPECT_GT(e.upper, e.value);
    // 4000 resamples of the type-1 quantile (the order statistic y_(ceil(p n))).
    const int B = 4000;
    std::vector<double> boot(B);
    std::vector<double> r(v.size());
    for (int b = 0; b < B; ++b) {
      std::uint64_t c = 0;
      for (auto& x : r) x = v[counter_below(77, 1000 + std::uint64_t(b), c, v.size())];
      const auto k = std::size_t(std::ceil(p * double(r.size()))) - 1;
      std::nth_element(r.begin(), r.begin() + std::ptrdiff_t(k), r.end());
      boot[std::size_t(b)] = r[k];
    }
    std::sort(boot.begin(), boot.end());
    const double lo = boot[std::size_t(0.025 * B)], hi = boot[std::size_t(0.975 * B)];
    const double width = e.upper - e.lower;
    EXPECT_NEAR(e.lower, lo, 0.1 * width);
    EXPECT_NEAR(e.upper, hi, 0.1 * width);
  }
}

// Over 400 replicates of n = 500 normal draws, the 95 % intervals of the 0.1- and 0.5-quantiles,
// the mean, the sd and P(X >= 1) cover the truth in 95 % +- 3.5 % of them (binomial sd 1.1 %).
TEST(Uncertainty, IntervalsCoverTheTruth) {
  const boost::math::normal Z;
  const double q10 = boost::math::quantile(Z, 0.1), p1 = boost::math::cdf(boost::math::complement(Z, 1.0));
  int cover_q10 = 0, cover_q50 = 0, cover_mean = 0, cover_sd = 0, cover_p = 0;
  const int R = 400;
  for (int rep = 0; rep < R; ++rep) {
    const auto y = normal_sample(500, 1000 + std::uint64_t(rep));
    const std::vector<std::uint8_t> flags(y.size(), 1);
    const double levels[] = {0.1, 0.5}, thresholds[] = {1.0};
    const Propagation p = propagate(y, flags, levels, thresholds, 0.95);
    auto in = [](const Estimate& e, double x) { return e.lower <= x && x <= e.upper; };
    cover_q10 += in(p.quantiles[0], q10);
    cover_q50 += in(p.quantiles[1], 0.0);
    cover_mean += in(p.mean, 0.0);
    cover_sd += in(p.sd, 1.0);
    cover_p += in(p.exceedance[0], p1);
  }
  for (const auto& [name, c] : {std::pair{"q10", cover_q10}, std::pair{"q50", cover_q50}, std::pair{"mean", cover_mean},
                                std::pair{"sd", cover_sd}, std::pair{"P(X >= 1)", cover_p}}) {
    SCOPED_TRACE(name);
    EXPECT_GT(double(c) / R, 0.915);
    EXPECT_LT(double(c) / R, 0.985);
  }
}

TEST(Uncertainty, PropagateCountsEventsAndLeavesNaNOut) {
  const std::vector<double> y = {0.0, 0.1, std::nan(""), 0.3, 0.2};
  const std::vector<std::uint8_t> flags = {0, 1, 0, 1, 1};
  const double levels[] = {0.5}, thresholds[] = {0.15, 0.3};
  const Propagation p = propagate(y, flags, levels, thresholds, 0.95);
  EXPECT_EQ(p.n, 5u);
  EXPECT_EQ(p.used, 4u);
  EXPECT_EQ(p.events, 3u);
  EXPECT_DOUBLE_EQ(p.event.value, 0.6);
  EXPECT_DOUBLE_EQ(p.mean.value, 0.15);
  EXPECT_DOUBLE_EQ(p.quantiles[0].value, 0.15);
  EXPECT_DOUBLE_EQ(p.exceedance[0].value, 0.5);   // 0.2, 0.3 of 4
  EXPECT_DOUBLE_EQ(p.exceedance[1].value, 0.25);  // >= 0.3 includes 0.3
}

// A closed form under normal inputs: y = sum a_i x_i with x_i ~ N(mu_i, s_i) independent is
// N(sum a_i mu_i, sqrt(sum a_i^2 s_i^2)); its quantiles and P(y >= t) are known exactly.
// Propagated through the quantile transform from 65536 scrambled Sobol points.
TEST(Uncertainty, LinearModelOfNormalInputsHasItsClosedForm) {
  const double a[] = {2.0, -1.0, 0.5}, mu[] = {1.0, 0.3, -2.0}, s[] = {0.1, 0.4, 1.0};
  std::vector<BoundedParameter> params(3);
  double my = 0, vy = 0;
  for (int i = 0; i < 3; ++i) {
    params[std::size_t(i)].key = "env.mu";
    params[std::size_t(i)].distribution.kind = DistributionKind::Normal;
    params[std::size_t(i)].distribution.mean = mu[i];
    params[std::size_t(i)].distribution.sd = s[i];
    params[std::size_t(i)].lower = -INFINITY;
    params[std::size_t(i)].upper = INFINITY;
    my += a[i] * mu[i];
    vy += a[i] * a[i] * s[i] * s[i];
  }
  const boost::math::normal Y(my, std::sqrt(vy));
  const std::uint64_t n = 65536;
  const PointSet ps = points_in_bounds(params, unit_points(SamplingMethod::Sobol, n, 3, 2024));
  std::vector<double> y(n);
  for (std::uint64_t i = 0; i < n; ++i) y[i] = a[0] * ps.value(i, 0) + a[1] * ps.value(i, 1) + a[2] * ps.value(i, 2);
  const std::vector<std::uint8_t> flags(n, 1);
  const double levels[] = {0.01, 0.05, 0.5, 0.95, 0.99}, thresholds[] = {my + 1.0};
  const Propagation p = propagate(y, flags, levels, thresholds, 0.95);
  const double sd = std::sqrt(vy);
  EXPECT_NEAR(p.mean.value, my, 1e-3 * sd);
  EXPECT_LE(p.mean.lower, my);
  EXPECT_GE(p.mean.upper, my);
  EXPECT_NEAR(p.sd.value, sd, 2e-3 * sd);
  for (std::size_t i = 0; i < std::size(levels); ++i) {
    SCOPED_TRACE(levels[i]);
    const double exact = boost::math::quantile(Y, levels[i]);
    EXPECT_NEAR(p.quantiles[i].value, exact, 5e-3 * sd);
    EXPECT_LE(p.quantiles[i].lower, exact);
    EXPECT_GE(p.quantiles[i].upper, exact);
  }
  const double p_exceed = boost::math::cdf(boost::math::complement(Y, my + 1.0));
  EXPECT_NEAR(p.exceedance[0].value, p_exceed, 2e-3);
  EXPECT_LE(p.exceedance[0].lower, p_exceed);
  EXPECT_GE(p.exceedance[0].upper, p_exceed);
}

// Designs fail where input 1 is high: input 1 is found, its failing range is its top, the
// others are within chance.
TEST(Uncertainty, InputShiftsFindWhatFailingDesignsShare) {
  const std::size_t n = 4096, d = 3;
  const auto u = unit_points(SamplingMethod::Sobol, n, d, 8);
  std::vector<double> x(u.size());
  std::vector<std::uint8_t> walk(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < d; ++j) x[i * d + j] = 10 + u[i * d + j];
    walk[i] = u[i * d + 1] < 0.9 ? 1 : 0;
  }
  const auto shifts = input_shifts(u, x, d, walk, 0.95);
  ASSERT_EQ(shifts.size(), d);
  EXPECT_EQ(shifts[0].input, 1u);
  EXPECT_NEAR(shifts[0].ks, 1.0, 1e-12);
  EXPECT_GT(shifts[0].median_unit, 0.9);
  EXPECT_NEAR(shifts[0].lower, 10.905, 2e-3);
  EXPECT_NEAR(shifts[0].upper, 10.995, 2e-3);
  EXPECT_NEAR(shifts[0].share_all, 0.09, 5e-3);
  for (std::size_t k = 1; k < d; ++k) EXPECT_LT(shifts[k].ks, shifts[k].critical) << shifts[k].input;
  // Every design walks: nothing to compare.
  EXPECT_TRUE(input_shifts(u, x, d, std::vector<std::uint8_t>(n, 1), 0.95).empty());
}

}  // namespace
}  // namespace pw
