// pipewalker/sweep/sampling.cpp — Sobol (Boost.Random), Latin hypercube and uniform random
// points; see sweep/sampling.hpp for the scrambling choice and determinism.
#include "sweep/sampling.hpp"

#include <cmath>
#include <stdexcept>

#include <boost/random/sobol.hpp>

namespace pw {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

double to_unit(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }

// Streams of counter_hash per purpose, so no two uses share random words.
constexpr std::uint64_t kStreamSobolShift = 1ULL << 62;
constexpr std::uint64_t kStreamLhsPermutation = 2ULL << 60;
constexpr std::uint64_t kStreamLhsJitter = 3ULL << 60;
constexpr std::uint64_t kStreamRandom = 4ULL << 60;

}  // namespace

std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return splitmix64(splitmix64(splitmix64(seed) ^ stream) ^ counter);
}

double counter_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return to_unit(counter_hash(seed, stream, counter));
}

std::uint64_t counter_below(std::uint64_t seed, std::uint64_t stream, std::uint64_t& counter, std::uint64_t bound) {
  // Lemire (2019), "Fast random integer generation in an interval": multiply-shift with rejection.
  __extension__ typedef unsigned __int128 u128;  // GCC/Clang; -Wpedantic would flag it otherwise
  const std::uint64_t threshold = (0 - bound) % bound;
  while (true) {
    const u128 m = static_cast<u128>(counter_hash(seed, stream, counter++)) * bound;
    if (static_cast<std::uint64_t>(m) >= threshold) return static_cast<std::uint64_t>(m >> 64);
  }
}

std::vector<double> sobol_points(std::uint64_t n, std::size_t d, std::uint64_t seed, SobolScramble scramble) {
  if (d == 0) throw std::invalid_argument("sobol_points: dimension 0");
  boost::random::sobol engine(d);  // 64-bit words; operator() yields the coordinates in order
  std::vector<std::uint64_t> shift(d, 0);
  if (scramble == SobolScramble::Shift)
    for (std::size_t j = 0; j < d; ++j) shift[j] = counter_hash(seed, kStreamSobolShift, j);
  std::vector<double> u(n * d);
  for (std::uint64_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < d; ++j) u[i * d + j] = to_unit(static_cast<std::uint64_t>(engine()) ^ shift[j]);
  return u;
}

std::vector<double> unit_points(SamplingMethod method, std::uint64_t n, std::size_t d, std::uint64_t seed,
                                SobolScramble scramble) {
  if (d == 0) throw std::invalid_argument("unit_points: dimension 0");
  switch (method) {
    case SamplingMethod::Sobol:
      return sobol_points(n, d, seed, scramble);
    case SamplingMethod::Random: {
      std::vector<double> u(n * d);
      for (std::uint64_t k = 0; k < n * d; ++k) u[k] = counter_uniform(seed, kStreamRandom, k);
      return u;
    }
    case SamplingMethod::Lhs: {
      std::vector<double> u(n * d);
      unit_points_block(method, n, d, seed, scramble, 0, n, u.data());
      return u;
    }
  }
  throw std::invalid_argument("unit_points: unknown method");
}

std::uint64_t lhs_stratum(std::uint64_t n, std::uint64_t seed, std::size_t dimension, std::uint64_t i) {
  // A balanced Feistel network on 2h bits (4^h >= n, so fewer than 4n values) of 4 rounds, each
  // round function a counter hash of (seed, dimension, right half, round): a pseudo-random
  // permutation of 0..4^h-1 (Luby-Rackoff). Cycle walking (Black & Rogaway 2002, "Ciphers with
  // arbitrary finite domains") applies it until the value lands in [0, n): a permutation of
  // 0..n-1, fewer than 4 applications on average.
  unsigned h = 1;
  while ((std::uint64_t{1} << (2 * h)) < n) ++h;
  const std::uint64_t mask = (std::uint64_t{1} << h) - 1;
  const std::uint64_t stream = kStreamLhsPermutation + dimension;
  std::uint64_t x = i;
  do {
    std::uint64_t left = x >> h, right = x & mask;
    for (std::uint64_t round = 0; round < 4; ++round) {
      const std::uint64_t f = counter_hash(seed, stream, (right << 2) | round) & mask;
      const std::uint64_t t = left ^ f;
      left = right;
      right = t;
    }
    x = (left << h) | right;
  } while (x >= n);
  return x;
}

void unit_points_block(SamplingMethod method, std::uint64_t n, std::size_t d, std::uint64_t seed,
                       SobolScramble scramble, std::uint64_t begin, std::uint64_t count, double* out) {
  if (d == 0) throw std::invalid_argument("unit_points_block: dimension 0");
  if (begin > n || count > n - begin) throw std::invalid_argument("unit_points_block: rows outside the set");
  switch (method) {
    case SamplingMethod::Sobol: {
      boost::random::sobol engine(d);
      engine.discard(begin * d);  // to point `begin`: Boost seeds at the Gray code of the index
      std::vector<std::uint64_t> shift(d, 0);
      if (scramble == SobolScramble::Shift)
        for (std::size_t j = 0; j < d; ++j) shift[j] = counter_hash(seed, kStreamSobolShift, j);
      for (std::uint64_t r = 0; r < count; ++r)
        for (std::size_t j = 0; j < d; ++j) out[r * d + j] = to_unit(static_cast<std::uint64_t>(engine()) ^ shift[j]);
      return;
    }
    case SamplingMethod::Random:
      for (std::uint64_t k = 0; k < count * d; ++k) out[k] = counter_uniform(seed, kStreamRandom, begin * d + k);
      return;
    case SamplingMethod::Lhs: {
      const double dn = static_cast<double>(n);
      for (std::uint64_t r = 0; r < count; ++r)
        for (std::size_t j = 0; j < d; ++j) {
          const std::uint64_t i = begin + r;
          const double k = static_cast<double>(lhs_stratum(n, seed, j, i));
          double x = (k + counter_uniform(seed, kStreamLhsJitter + j, i)) / dn;
          // Rounding may carry k + U up to k + 1: keep the point inside its stratum.
          while (x * dn >= k + 1) x = std::nextafter(x, 0.0);
          while (x * dn < k) x = std::nextafter(x, 1.0);
          out[r * d + j] = x;
        }
      return;
    }
  }
  throw std::invalid_argument("unit_points_block: unknown method");
}

double map_to_bounds(double u, double lower, double upper) {
  const double x = lower + u * (upper - lower);
  return x < lower ? lower : x > upper ? upper : x;
}

}  // namespace pw
