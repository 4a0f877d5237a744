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
  for (std::uint64_t n : {2ULL, 7ULL, 100ULL, 1000ULL}) {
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
