// pipewalker/sweep/sensitivity.cpp — Saltelli design and Sobol indices (S1 Saltelli 2010, ST
// Jansen 1999), Morris trajectories and elementary effects; see sweep/sensitivity.hpp.
#include "sweep/sensitivity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>

#include "sweep/sampling.hpp"

namespace pw {
namespace {

constexpr std::uint64_t kStreamBootstrap = 5ULL << 60;
constexpr std::uint64_t kStreamMorris = 6ULL << 60;
constexpr double kRoundingSpread = 1e-13;  // sd / |mean| below this: the output is constant up to rounding

double sample_sd(std::span<const double> v) {  // n - 1 denominator
  if (v.size() < 2) return 0.0;
  const double m = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size() - 1));
}

// S1 and ST of every input from the blocks listed in `rows` (indices into the usable blocks).
struct Blocks {
  std::size_t d;
  std::vector<const double*> block;  // usable blocks, each d + 2 outputs
};

void estimate(const Blocks& b, std::span<const std::size_t> rows, std::span<double> S1, std::span<double> ST,
              double* variance = nullptr, double* mean_out = nullptr) {
  const std::size_t d = b.d, n = rows.size();
  double mean = 0;
  for (std::size_t r : rows) mean += b.block[r][0] + b.block[r][d + 1];
  mean /= double(2 * n);
  double var = 0;
  for (std::size_t r : rows) {
    const double a = b.block[r][0] - mean, bb = b.block[r][d + 1] - mean;
    var += a * a + bb * bb;
  }
  var /= double(2 * n);
  for (std::size_t i = 0; i < d; ++i) {
    double s1 = 0, st = 0;
    for (std::size_t r : rows) {
      const double* y = b.block[r];
      const double fA = y[0], fAB = y[1 + i], fB = y[d + 1];
      s1 += (fB - mean) * (fAB - fA);  // centred: exact for any mean (the plain f(B) loses it to the mean)
      st += (fA - fAB) * (fA - fAB);
    }
    S1[i] = var > 0 ? s1 / double(n) / var : std::nan("");
    ST[i] = var > 0 ? 0.5 * st / double(n) / var : std::nan("");
  }
  if (variance) *variance = var;
  if (mean_out) *mean_out = mean;
}

// Indices 0..n-1 drawn with replacement, resample b of the seeded stream.
void resample(std::uint64_t seed, int b, std::size_t n, std::vector<std::size_t>& rows) {
  rows.resize(n);
  std::uint64_t counter = 0;
  for (std::size_t k = 0; k < n; ++k)
    rows[k] = counter_below(seed, kStreamBootstrap + std::uint64_t(b), counter, n);
}

}  // namespace

double normal_half_width(double confidence) {
  if (!(confidence > 0 && confidence < 1)) throw std::invalid_argument("confidence must be in (0, 1)");
  return boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * confidence);
}

std::vector<double> saltelli_design(std::uint64_t n, std::size_t d, std::uint64_t seed, SobolScramble scramble) {
  if (d == 0) throw std::invalid_argument("saltelli_design: no parameters");
  const std::vector<double> ab = sobol_points(n, 2 * d, seed, scramble);  // (n, 2d): A | B
  const std::size_t rows_per = d + 2;
  std::vector<double> x(n * rows_per * d);
  for (std::uint64_t j = 0; j < n; ++j) {
    const double* A = &ab[j * 2 * d];
    const double* B = A + d;
    double* out = &x[j * rows_per * d];
    std::copy(A, A + d, out);                                    // A_j
    for (std::size_t i = 0; i < d; ++i) {                        // A_B^i_j
      double* row = out + (1 + i) * d;
      std::copy(A, A + d, row);
      row[i] = B[i];
    }
    std::copy(B, B + d, out + (d + 1) * d);                      // B_j
  }
  return x;
}

SobolIndices sobol_indices(std::span<const double> y, std::size_t d, int bootstrap, std::uint64_t seed,
                           double confidence) {
  if (d == 0 || y.size() % (d + 2) != 0)
    throw std::invalid_argument("sobol_indices: expected n (d + 2) outputs");
  Blocks b{d, {}};
  for (std::size_t j = 0; j < y.size() / (d + 2); ++j) {
    const double* blk = &y[j * (d + 2)];
    if (std::all_of(blk, blk + d + 2, [](double v) { return std::isfinite(v); })) b.block.push_back(blk);
  }
  const std::size_t n = b.block.size();
  if (n < 2) throw std::invalid_argument("sobol_indices: fewer than 2 base samples with a finite output");
  SobolIndices out;
  out.used = n;
  out.S1.resize(d);
  out.ST.resize(d);
  out.S1_conf.assign(d, std::nan(""));
  out.ST_conf.assign(d, std::nan(""));
  std::vector<std::size_t> rows(n);
  std::iota(rows.begin(), rows.end(), std::size_t{0});
  estimate(b, rows, out.S1, out.ST, &out.variance, &out.mean);
  if (!(out.variance > 0)) throw std::invalid_argument("sobol_indices: the output is constant (variance 0)");
  // A spread of a few units in the last place of the mean is floating-point rounding, not variation.
  if (std::sqrt(out.variance) <= kRoundingSpread * std::abs(out.mean)) {
    char buf[200];
    std::snprintf(buf, sizeof buf, "sobol_indices: the output varies only at the level of floating-point rounding "
                  "(sd %.3g against mean %.17g)", std::sqrt(out.variance), out.mean);
    throw std::invalid_argument(buf);
  }
  if (bootstrap >= 2) {
    std::vector<double> s1(std::size_t(bootstrap) * d), st(std::size_t(bootstrap) * d);  // (bootstrap, d)
    for (int r = 0; r < bootstrap; ++r) {
      resample(seed, r, n, rows);
      estimate(b, rows, std::span(&s1[std::size_t(r) * d], d), std::span(&st[std::size_t(r) * d], d));
    }
    const double z = normal_half_width(confidence);
    std::vector<double> col(static_cast<std::size_t>(bootstrap));
    for (std::size_t i = 0; i < d; ++i) {
      // A resample with zero variance (all equal outputs) gives NaN; leave it out.
      auto sd_of = [&](const std::vector<double>& m) {
        col.clear();
        for (int r = 0; r < bootstrap; ++r)
          if (std::isfinite(m[std::size_t(r) * d + i])) col.push_back(m[std::size_t(r) * d + i]);
        return z * sample_sd(col);
      };
      out.S1_conf[i] = sd_of(s1);
      out.ST_conf[i] = sd_of(st);
    }
  }
  return out;
}

std::vector<double> morris_design(std::uint64_t r, std::size_t d, int levels, std::uint64_t seed) {
  if (d == 0) throw std::invalid_argument("morris_design: no parameters");
  if (levels < 2 || levels % 2) throw std::invalid_argument("morris_design: levels must be even and >= 2");
  const double step = 1.0 / double(levels - 1);
  const int half = levels / 2;               // base levels 0 .. p/2 - 1, so x + Delta <= 1
  const double delta = double(half) * step;  // p / (2 (p - 1))
  std::vector<double> x(r * (d + 1) * d);
  std::vector<std::size_t> order(d);
  std::vector<double> cur(d), other(d);
  for (std::uint64_t t = 0; t < r; ++t) {
    std::uint64_t counter = 0;
    const std::uint64_t stream = kStreamMorris + t;
    for (std::size_t i = 0; i < d; ++i) {
      const double base = double(counter_below(seed, stream, counter, std::uint64_t(half))) * step;
      const bool up = counter_below(seed, stream, counter, 2) == 0;
      cur[i] = up ? base : std::min(1.0, base + delta);
      other[i] = up ? std::min(1.0, base + delta) : base;
    }
    std::iota(order.begin(), order.end(), std::size_t{0});
    for (std::size_t i = d; i > 1; --i) std::swap(order[i - 1], order[counter_below(seed, stream, counter, i)]);
    double* out = &x[t * (d + 1) * d];
    std::copy(cur.begin(), cur.end(), out);
    for (std::size_t k = 0; k < d; ++k) {
      cur[order[k]] = other[order[k]];
      std::copy(cur.begin(), cur.end(), out + (k + 1) * d);
    }
  }
  return x;
}

MorrisIndices morris_indices(std::span<const double> x, std::span<const double> y, std::size_t d, int bootstrap,
                             std::uint64_t seed, double confidence) {
  if (d == 0 || y.size() % (d + 1) != 0 || x.size() != y.size() * d)
    throw std::invalid_argument("morris_indices: expected r (d + 1) rows of d coordinates and r (d + 1) outputs");
  const std::size_t r = y.size() / (d + 1);
  std::vector<std::vector<double>> ee(d);  // elementary effects of each input
  for (std::size_t t = 0; t < r; ++t) {
    for (std::size_t k = 0; k < d; ++k) {
      const std::size_t row = t * (d + 1) + k;
      const double* x0 = &x[row * d];
      const double* x1 = x0 + d;
      std::size_t moved = d;
      for (std::size_t i = 0; i < d; ++i)
        if (x0[i] != x1[i]) {
          if (moved != d) throw std::invalid_argument("morris_indices: a step moves more than one coordinate");
          moved = i;
        }
      if (moved == d) throw std::invalid_argument("morris_indices: a step moves no coordinate");
      if (std::isfinite(y[row]) && std::isfinite(y[row + 1]))
        ee[moved].push_back((y[row + 1] - y[row]) / (x1[moved] - x0[moved]));
    }
  }
  MorrisIndices out;
  const double z = normal_half_width(confidence);
  std::vector<std::size_t> rows;
  std::vector<double> boot;
  for (std::size_t i = 0; i < d; ++i) {
    const auto& e = ee[i];
    const double n = double(e.size());
    out.effects.push_back(e.size());
    if (e.empty()) {
      for (auto* v : {&out.mu, &out.mu_star, &out.sigma, &out.mu_star_conf}) v->push_back(std::nan(""));
      continue;
    }
    double mu = 0, mu_star = 0;
    for (double v : e) mu += v, mu_star += std::abs(v);
    out.mu.push_back(mu / n);
    out.mu_star.push_back(mu_star / n);
    out.sigma.push_back(e.size() >= 2 ? sample_sd(e) : std::nan(""));
    double conf = std::nan("");
    if (bootstrap >= 2 && e.size() >= 2) {
      boot.clear();
      for (int b = 0; b < bootstrap; ++b) {
        resample(seed ^ (0x9e37ULL * (i + 1)), b, e.size(), rows);
        double m = 0;
        for (std::size_t k : rows) m += std::abs(e[k]);
        boot.push_back(m / n);
      }
      conf = z * sample_sd(boot);
    }
    out.mu_star_conf.push_back(conf);
  }
  return out;
}

}  // namespace pw
