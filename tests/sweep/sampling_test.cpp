// sweep/sampling: Sobol points are Boost's (and the Joe-Kuo sequence), the digital shift keeps
// the net's stratification, LHS stratifies every dimension, every method is deterministic.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include <boost/random/sobol.hpp>

#include "sweep/sampling.hpp"

namespace pw {
namespace {

TEST(Sampling, SobolUnscrambledEqualsBoostSequence) {
  const std::size_t d = 7;
  const std::uint64_t n = 300;
  const auto u = sobol_points(n, d, 123, SobolScramble::None);
  boost::random::sobol engine(d);
  for (std::uint64_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < d; ++j) {
      const std::uint64_t w = engine();
      EXPECT_EQ(u[i * d + j], double(w >> 11) * 0x1.0p-53) << i << "," << j;
    }
}

TEST(Sampling, SobolFirstPointsAreJoeKuo) {
  // scipy.stats.qmc.Sobol(5, scramble=False) rows 1..8 (same Joe-Kuo direction numbers; Boost
  // skips row 0, the origin).
  const double expected[8][5] = {{0.5, 0.5, 0.5, 0.5, 0.5},          {0.75, 0.25, 0.25, 0.25, 0.75},
                                 {0.25, 0.75, 0.75, 0.75, 0.25},     {0.375, 0.375, 0.625, 0.875, 0.375},
                                 {0.875, 0.875, 0.125, 0.375, 0.875}, {0.625, 0.125, 0.875, 0.625, 0.625},
                                 {0.125, 0.625, 0.375, 0.125, 0.125}, {0.1875, 0.3125, 0.9375, 0.4375, 0.5625}};
  const auto u = sobol_points(8, 5, 0, SobolScramble::None);
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 5; ++j) EXPECT_EQ(u[std::size_t(i * 5 + j)], expected[i][j]) << i << "," << j;
}

TEST(Sampling, SobolShiftIsAnXorOfBoostsWordsAndKeepsStrata) {
  const std::size_t d = 4;
  const std::uint64_t n = 256;
  const auto plain = sobol_points(n, d, 9, SobolScramble::None);
  const auto a = sobol_points(n, d, 9, SobolScramble::Shift);
  const auto b = sobol_points(n, d, 10, SobolScramble::Shift);
  EXPECT_NE(a, plain);
  EXPECT_NE(a, b);
  EXPECT_EQ(a, sobol_points(n, d, 9, SobolScramble::Shift));
  // Per dimension, the shifted coordinates are the plain ones XOR one 53-bit word.
  for (std::size_t j = 0; j < d; ++j) {
    auto bits = [](double x) { return std::uint64_t(std::ldexp(x, 53)); };
    const std::uint64_t s = bits(a[j]) ^ bits(plain[j]);
    for (std::uint64_t i = 0; i < n; ++i) EXPECT_EQ(bits(a[i * d + j]) ^ bits(plain[i * d + j]), s);
  }
  // Sobol points 0..255 are a (0, 8, 1)-net in each dimension: Boost's first 255 (points 1..255)
  // fill 255 distinct strata of width 1/256, the origin's stratum empty. A digital shift maps
  // strata onto strata (XOR of the top 8 bits), so it keeps exactly that.
  for (std::size_t j = 0; j < d; ++j) {
    std::vector<int> count(256, 0);
    for (std::uint64_t i = 0; i < 255; ++i) ++count[std::size_t(a[i * d + j] * 256)];
    EXPECT_EQ(std::count(count.begin(), count.end(), 1), 255) << j;
    EXPECT_EQ(std::count(count.begin(), count.end(), 0), 1) << j;
  }
}

TEST(Sampling, LhsHoldsOnePointPerStratumInEveryDimension) {
  for (std::uint64_t n : {2ULL, 3ULL, 7ULL, 64ULL, 100ULL, 1000ULL, 4097ULL, 10007ULL}) {
    const std::size_t d = 5;
    const auto u = unit_points(SamplingMethod::Lhs, n, d, 42);
    for (std::size_t j = 0; j < d; ++j) {
      std::vector<int> count(n, 0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double x = u[i * d + j];
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        ++count[std::size_t(std::floor(x * double(n)))];
      }
      EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; })) << "n " << n << " dim " << j;
    }
  }
}

// Issue 22 (16): a chunk's points generated on their own are the whole set's rows, double for
// double: Sobol (both scrambles) against sobol_points, random against unit_points (the whole-set
// generators, unchanged), for several n, d, seeds and chunk boundaries.
TEST(Sampling, BlocksAreTheWholeSetsRowsForSobolAndRandom) {
  for (std::uint64_t n : {2ULL, 300ULL, 4097ULL, 20000ULL})
    for (std::size_t d : {std::size_t{1}, std::size_t{3}, std::size_t{8}})
      for (std::uint64_t seed : {0ULL, 7ULL, 123456789ULL})
        for (auto m : {SamplingMethod::Sobol, SamplingMethod::Random})
          for (auto scr : {SobolScramble::None, SobolScramble::Shift}) {
            if (m == SamplingMethod::Random && scr == SobolScramble::None) continue;
            const auto whole = m == SamplingMethod::Sobol ? sobol_points(n, d, seed, scr) : unit_points(m, n, d, seed);
            for (std::uint64_t chunk : std::initializer_list<std::uint64_t>{1, 3, 256, 1000, 4096, n}) {
              std::vector<double> got(n * d, -1.0);
              for (std::uint64_t b = 0; b < n; b += chunk)
                unit_points_block(m, n, d, seed, scr, b, std::min(chunk, n - b), got.data() + b * d);
              ASSERT_EQ(got, whole) << word(m) << " " << word(scr) << " n " << n << " d " << d << " seed " << seed
                                    << " chunk " << chunk;
              if (chunk == 1 && n > 1000) break;  // the one-row blocks of the large sets: once is enough
            }
          }
  // A far seek: rows 2^20 + 3 .. + 5 of a set of 2^20 + 8 (Boost seeks by the index's Gray code).
  const std::uint64_t n = (1ULL << 20) + 8, b = (1ULL << 20) + 3;
  const auto whole = sobol_points(n, 3, 11, SobolScramble::Shift);
  std::vector<double> got(5 * 3);
  unit_points_block(SamplingMethod::Sobol, n, 3, 11, SobolScramble::Shift, b, 5, got.data());
  EXPECT_TRUE(std::equal(got.begin(), got.end(), whole.begin() + std::ptrdiff_t(b * 3)));
  EXPECT_THROW(unit_points_block(SamplingMethod::Sobol, 10, 3, 1, SobolScramble::Shift, 8, 3, got.data()),
               std::invalid_argument);
}

// LHS's permutation is one (every stratum taken once) for n of every kind, and seeded per
// dimension; a chunk's lhs points are the whole set's rows.
TEST(Sampling, LhsStratumIsAPermutationAndBlocksAreRows) {
  for (std::uint64_t n : {1ULL, 2ULL, 3ULL, 5ULL, 16ULL, 17ULL, 100ULL, 4095ULL, 4097ULL, 65537ULL}) {
    for (std::uint64_t seed : {0ULL, 42ULL})
      for (std::size_t j = 0; j < 3; ++j) {
        std::vector<int> hit(n, 0);
        for (std::uint64_t i = 0; i < n; ++i) {
          const std::uint64_t k = lhs_stratum(n, seed, j, i);
          ASSERT_LT(k, n);
          ++hit[k];
        }
        EXPECT_TRUE(std::all_of(hit.begin(), hit.end(), [](int c) { return c == 1; })) << n << " " << seed << " " << j;
      }
  }
  const std::uint64_t n = 10007;
  std::vector<std::uint64_t> a(n), b(n), c(n);
  for (std::uint64_t i = 0; i < n; ++i) {
    a[i] = lhs_stratum(n, 5, 0, i);
    b[i] = lhs_stratum(n, 5, 1, i);
    c[i] = lhs_stratum(n, 6, 0, i);
  }
  EXPECT_NE(a, b);
  EXPECT_NE(a, c);
  // Pseudo-random: the rank correlation of i and pi(i), and of two dimensions, near 0 (|r| < 4/sqrt(n)).
  auto corr = [&](const std::vector<std::uint64_t>& x, const std::vector<std::uint64_t>& y) {
    double sxy = 0, m = double(n - 1) / 2, sxx = 0;
    for (std::uint64_t i = 0; i < n; ++i) {
      sxy += (double(x[i]) - m) * (double(y[i]) - m);
      sxx += (double(x[i]) - m) * (double(x[i]) - m);
    }
    return sxy / sxx;
  };
  std::vector<std::uint64_t> id(n);
  for (std::uint64_t i = 0; i < n; ++i) id[i] = i;
  EXPECT_LT(std::abs(corr(id, a)), 4 / std::sqrt(double(n)));
  EXPECT_LT(std::abs(corr(a, b)), 4 / std::sqrt(double(n)));
  for (std::uint64_t m : {7ULL, 4097ULL}) {
    const auto whole = unit_points(SamplingMethod::Lhs, m, 4, 9);
    std::vector<double> got(m * 4);
    for (std::uint64_t k = 0; k < m; k += 1000)
      unit_points_block(SamplingMethod::Lhs, m, 4, 9, SobolScramble::Shift, k, std::min<std::uint64_t>(1000, m - k),
                        got.data() + k * 4);
    EXPECT_EQ(got, whole) << m;
  }
}

TEST(Sampling, DeterministicAndSeeded) {
  for (auto m : {SamplingMethod::Sobol, SamplingMethod::Lhs, SamplingMethod::Random}) {
    const auto a = unit_points(m, 64, 3, 7), b = unit_points(m, 64, 3, 7), c = unit_points(m, 64, 3, 8);
    EXPECT_EQ(a, b) << word(m);
    EXPECT_NE(a, c) << word(m);
    for (double x : a) {
      EXPECT_GE(x, 0.0);
      EXPECT_LT(x, 1.0);
    }
  }
  // Random and Sobol: point i depends on i and the seed only (a prefix of a longer set).
  for (auto m : {SamplingMethod::Sobol, SamplingMethod::Random}) {
    const auto a = unit_points(m, 10, 3, 5), b = unit_points(m, 1000, 3, 5);
    EXPECT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << word(m);
  }
}

TEST(Sampling, RandomIsRoughlyUniform) {
  const auto u = unit_points(SamplingMethod::Random, 20000, 2, 1);
  double mean = 0, var = 0;
  for (double x : u) mean += x;
  mean /= double(u.size());
  for (double x : u) var += (x - mean) * (x - mean);
  var /= double(u.size());
  EXPECT_NEAR(mean, 0.5, 0.01);
  EXPECT_NEAR(var, 1.0 / 12, 0.003);
}

TEST(Sampling, CounterBelowIsUnbiasedAndInRange) {
  std::uint64_t counter = 0;
  std::vector<int> hist(3, 0);
  for (int k = 0; k < 30000; ++k) {
    auto v = counter_below(1, 2, counter, 3);
    ASSERT_LT(v, 3u);
    ++hist[v];
  }
  for (int h : hist) EXPECT_NEAR(h, 10000, 400);
}

TEST(Sampling, MapToBoundsStaysInside) {
  EXPECT_EQ(map_to_bounds(0.0, -1.0, 3.0), -1.0);
  EXPECT_EQ(map_to_bounds(0.25, -1.0, 3.0), 0.0);
  EXPECT_EQ(map_to_bounds(1.0, 0.1, 0.3), 0.3);
  EXPECT_LE(map_to_bounds(std::nextafter(1.0, 0.0), 0.1, 0.30000000000000004), 0.30000000000000004);
}

}  // namespace
}  // namespace pw
