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
      std::vector<std::uint64_t> perm(n);
      const double dn = static_cast<double>(n);
      for (std::size_t j = 0; j < d; ++j) {
        // Fisher-Yates with the counter stream of dimension j.
        for (std::uint64_t i = 0; i < n; ++i) perm[i] = i;
        std::uint64_t counter = 0;
        for (std::uint64_t i = n; i > 1; --i) std::swap(perm[i - 1], perm[counter_below(seed, kStreamLhsPermutation + j, counter, i)]);
        for (std::uint64_t i = 0; i < n; ++i) {
          const double k = static_cast<double>(perm[i]);
          double x = (k + counter_uniform(seed, kStreamLhsJitter + j, i)) / dn;
          // Rounding may carry k + U up to k + 1: keep the point inside its stratum.
          while (x * dn >= k + 1) x = std::nextafter(x, 0.0);
          while (x * dn < k) x = std::nextafter(x, 1.0);
          u[i * d + j] = x;
        }
      }
      return u;
    }
  }
  throw std::invalid_argument("unit_points: unknown method");
}

double map_to_bounds(double u, double lower, double upper) {
  const double x = lower + u * (upper - lower);
  return x < lower ? lower : x > upper ? upper : x;
}

}  // namespace pw
