// pipewalker/sweep/uncertainty.hpp — propagation estimates over a sample of outputs: the
// probability of an event, the mean, sd and quantiles of an output, and which inputs the designs
// that fail share. It knows nothing of the robot: outputs are doubles, events 0/1 flags.
//
// Every figure comes with an interval at `confidence` (0.95 in the job's default), computed in
// closed form, so it is the same for any thread count, chunking or resume and costs O(n log n):
//  * a probability k / n: Wilson's score interval (Wilson 1927), good also at k = 0 or n;
//  * the mean: mean +- z s / sqrt(n) (s the sample sd, n - 1 denominator);
//  * the sd: s +- z se(s), se(s) = sqrt((m4 - s^4 (n - 3) / (n - 1)) / n) / (2 s) (the delta
//    method on the sample variance; m4 the fourth central moment), the lower end at least 0;
//  * the p-quantile: type 7 (linear between order statistics, numpy's default) for the value;
//    the interval is the exact bootstrap percentile interval of the order statistic y_(k),
//    k = ceil(p n): a bootstrap resample has at most j values <= y_(j) with probability
//    P(Binomial(n, j / n) >= k), so its alpha/2 and 1 - alpha/2 points are order statistics
//    found by bisection on Boost.Math's binomial (no resampling: the limit of infinitely many).
// The intervals treat the n points as independent draws: for a scrambled Sobol or LHS set, whose
// estimates vary less than a plain Monte Carlo's, they are conservative.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace pw {

struct Estimate {
  double value = std::numeric_limits<double>::quiet_NaN();
  double lower = std::numeric_limits<double>::quiet_NaN(), upper = std::numeric_limits<double>::quiet_NaN();
};

// k of n with Wilson's interval; n = 0: NaN.
Estimate wilson(std::uint64_t k, std::uint64_t n, double confidence);

// The type-7 p-quantile of ascending `sorted` (non-empty), p in [0, 1].
double sample_quantile(std::span<const double> sorted, double p);
// With its exact bootstrap percentile interval (see above).
Estimate quantile_estimate(std::span<const double> sorted, double p, double confidence);

struct Propagation {
  std::uint64_t n = 0;        // outputs given
  std::uint64_t used = 0;     // finite ones (NaN: no value, left out)
  std::uint64_t events = 0;   // flags set (designs that walk)
  Estimate event;             // P(flag): events / n
  Estimate mean, sd;          // of the used outputs
  std::vector<double> levels;       // quantile levels
  std::vector<Estimate> quantiles;  // (levels)
  std::vector<double> thresholds;
  std::vector<Estimate> exceedance; // (thresholds) P(y >= t) over the used outputs
};

// y (n): outputs, NaN left out; flags (n): the event of each (1: the design walks).
Propagation propagate(std::span<const double> y, std::span<const std::uint8_t> flags, std::span<const double> levels,
                      std::span<const double> thresholds, double confidence);

// How the designs whose flag is 0 differ in one input from those whose flag is 1.
struct InputShift {
  std::size_t input = 0;
  double ks = 0;          // two-sample Kolmogorov-Smirnov distance of the input's unit coordinate
  double critical = 0;    // the distance a real difference exceeds at `confidence` (asymptotic)
  double lower = 0, upper = 0;  // the central 90 % of the flag-0 designs' values of the input
  double share_all = 0;   // the share of all designs with the input in [lower, upper]
  double median_unit = 0; // the flag-0 designs' median unit coordinate (< 0.5: low values)
};

// For every input j of the points (unit (n, d): the sampled set's unit coordinates, values (n, d)
// the designs' values), ranked by ks, largest first; empty when every flag or none is set.
std::vector<InputShift> input_shifts(std::span<const double> unit, std::span<const double> values, std::size_t d,
                                     std::span<const std::uint8_t> flags, double confidence);

}  // namespace pw
