// pipewalker/sweep/uncertainty.cpp — see sweep/uncertainty.hpp.
#include "sweep/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/binomial.hpp>

#include "sweep/sensitivity.hpp"

namespace pw {

Estimate wilson(std::uint64_t k, std::uint64_t n, double confidence) {
  if (n == 0) return {};
  const double z = normal_half_width(confidence), nn = double(n), p = double(k) / nn;
  const double denom = 1 + z * z / nn;
  const double centre = (p + z * z / (2 * nn)) / denom;
  const double half = z * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn)) / denom;
  return {p, k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

double sample_quantile(std::span<const double> s, double p) {
  if (s.empty()) throw std::invalid_argument("sample_quantile: no values");
  const double h = double(s.size() - 1) * std::clamp(p, 0.0, 1.0);
  const auto lo = std::size_t(std::floor(h));
  if (lo + 1 >= s.size()) return s.back();
  return s[lo] + (h - double(lo)) * (s[lo + 1] - s[lo]);
}

Estimate quantile_estimate(std::span<const double> s, double p, double confidence) {
  const std::size_t n = s.size();
  Estimate e;
  e.value = sample_quantile(s, p);
  const double alpha = 1 - confidence;
  const auto k = std::max<std::uint64_t>(1, std::uint64_t(std::ceil(p * double(n))));
  // G(j) = P(the bootstrap's k-th order statistic <= y_(j)) = P(Binomial(n, j / n) >= k).
  auto G = [&](std::uint64_t j) {
    if (j >= n) return 1.0;
    const boost::math::binomial_distribution<double> b(double(n), double(j) / double(n));
    return boost::math::cdf(boost::math::complement(b, double(k - 1)));
  };
  auto first_at_least = [&](double level) {  // smallest j in [1, n] with G(j) >= level
    std::uint64_t lo = 1, hi = n;
    while (lo < hi) {
      const std::uint64_t mid = lo + (hi - lo) / 2;
      if (G(mid) >= level) hi = mid;
      else lo = mid + 1;
    }
    return lo;
  };
  e.lower = s[first_at_least(alpha / 2) - 1];
  e.upper = s[first_at_least(1 - alpha / 2) - 1];
  return e;
}

Propagation propagate(std::span<const double> y, std::span<const std::uint8_t> flags, std::span<const double> levels,
                      std::span<const double> thresholds, double confidence) {
  if (flags.size() != y.size()) throw std::invalid_argument("propagate: one flag per output expected");
  Propagation r;
  r.n = y.size();
  for (std::uint8_t f : flags) r.events += f ? 1 : 0;
  r.event = wilson(r.events, r.n, confidence);
  std::vector<double> v;
  v.reserve(y.size());
  for (double x : y)
    if (std::isfinite(x)) v.push_back(x);
  r.used = v.size();
  r.levels.assign(levels.begin(), levels.end());
  r.thresholds.assign(thresholds.begin(), thresholds.end());
  r.quantiles.assign(levels.size(), Estimate{});
  r.exceedance.assign(thresholds.size(), Estimate{});
  if (v.empty()) return r;
  const double z = normal_half_width(confidence), n = double(v.size());
  double m = 0;
  for (double x : v) m += x;
  m /= n;
  double m2 = 0, m4 = 0;
  for (double x : v) {
    const double d2 = (x - m) * (x - m);
    m2 += d2;
    m4 += d2 * d2;
  }
  m4 /= n;
  r.mean.value = m;
  if (v.size() >= 2) {
    const double s2 = m2 / (n - 1), s = std::sqrt(s2);
    r.mean.lower = m - z * s / std::sqrt(n);
    r.mean.upper = m + z * s / std::sqrt(n);
    r.sd.value = s;
    if (s > 0) {
      const double var_s2 = std::max(0.0, (m4 - s2 * s2 * (n - 3) / (n - 1)) / n);
      const double se = std::sqrt(var_s2) / (2 * s);
      r.sd.lower = std::max(0.0, s - z * se);
      r.sd.upper = s + z * se;
    } else {
      r.sd.lower = r.sd.upper = 0;
    }
  }
  std::sort(v.begin(), v.end());
  for (std::size_t i = 0; i < levels.size(); ++i) r.quantiles[i] = quantile_estimate(v, levels[i], confidence);
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    const auto below = std::uint64_t(std::lower_bound(v.begin(), v.end(), thresholds[i]) - v.begin());
    r.exceedance[i] = wilson(v.size() - below, v.size(), confidence);
  }
  return r;
}

std::vector<InputShift> input_shifts(std::span<const double> unit, std::span<const double> values, std::size_t d,
                                     std::span<const std::uint8_t> flags, double confidence) {
  const std::size_t n = flags.size();
  if (d == 0 || unit.size() != n * d || values.size() != n * d)
    throw std::invalid_argument("input_shifts: expected (n, d) unit points and values for n flags");
  std::size_t n1 = 0;
  for (std::uint8_t f : flags) n1 += f ? 1 : 0;
  const std::size_t n0 = n - n1;
  std::vector<InputShift> out;
  if (n0 == 0 || n1 == 0) return out;
  const double c = std::sqrt(-0.5 * std::log((1 - confidence) / 2));
  const double critical = c * std::sqrt(double(n0 + n1) / (double(n0) * double(n1)));
  std::vector<double> u0, u1, x0, all;
  for (std::size_t j = 0; j < d; ++j) {
    u0.clear();
    u1.clear();
    x0.clear();
    all.clear();
    for (std::size_t i = 0; i < n; ++i) {
      (flags[i] ? u1 : u0).push_back(unit[i * d + j]);
      if (!flags[i]) x0.push_back(values[i * d + j]);
    }
    std::sort(u0.begin(), u0.end());
    std::sort(u1.begin(), u1.end());
    std::sort(x0.begin(), x0.end());
    // D = sup |F0 - F1| over the merged sample, ties stepped together.
    double D = 0;
    std::size_t a = 0, b = 0;
    while (a < u0.size() || b < u1.size()) {
      const double t = b == u1.size() || (a < u0.size() && u0[a] <= u1[b]) ? u0[a] : u1[b];
      while (a < u0.size() && u0[a] <= t) ++a;
      while (b < u1.size() && u1[b] <= t) ++b;
      D = std::max(D, std::abs(double(a) / double(n0) - double(b) / double(n1)));
    }
    InputShift s;
    s.input = j;
    s.ks = D;
    s.critical = critical;
    s.lower = sample_quantile(x0, 0.05);
    s.upper = sample_quantile(x0, 0.95);
    s.median_unit = sample_quantile(u0, 0.5);
    std::size_t inside = 0;
    for (std::size_t i = 0; i < n; ++i) inside += values[i * d + j] >= s.lower && values[i * d + j] <= s.upper ? 1 : 0;
    s.share_all = double(inside) / double(n);
    out.push_back(s);
  }
  std::stable_sort(out.begin(), out.end(), [](const InputShift& x, const InputShift& y) { return x.ks > y.ks; });
  return out;
}

}  // namespace pw
