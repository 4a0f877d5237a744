// pipewalker/job/distribution.hpp — the distribution of a sampled parameter: a [sweep] sampled
// axis, a [sensitivity] or an [uncertainty] parameter. The description only; the unit points of
// a sampled set are mapped onto it by its quantile function (sweep/quantile_transform.hpp).
//
// A job writes one inline table per parameter (io/key_readers.cpp reads it, job/key_text.cpp
// writes it back):
//   { key = K, lower = A, upper = B }                                   uniform on [A, B] (the default)
//   { key = K, distribution = "normal", mean = M, sd = S }              normal, cut by truncate = k
//                                                                       (at M +- k S) or lower/upper
//   { key = K, distribution = "lognormal", median = M, log_sd = S }     log X normal(log M, S); or by
//   { key = K, distribution = "lognormal", mean = M, sd = S }           X's own mean and sd; cut as normal
//                                                                       (truncate = k: at M exp(+-k S))
//   { key = K, distribution = "triangular", lower = A, mode = C, upper = B }
// A cut distribution is the distribution restricted to [lower, upper] and renormalised.
#pragma once

#include <limits>
#include <string>

#include "core/words.hpp"

namespace pw {

enum class DistributionKind { Uniform, Normal, Lognormal, Triangular };
PW_ENUM_WORDS(DistributionKind, "uniform", "normal", "lognormal", "triangular");

// The shape of a parameter's distribution; where it lies (its ends, or where it is cut) is the
// parameter's [lower, upper] (job/sweep_spec.hpp: BoundedParameter). NaN: not given.
struct Distribution {
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  DistributionKind kind = DistributionKind::Uniform;
  double mean = kNone, sd = kNone;       // normal; lognormal given by the value's mean and sd
  double median = kNone, log_sd = kNone; // lognormal given by its median exp(mu) and sigma of log X
  double mode = kNone;                   // triangular
  double truncate = kNone;               // normal, lognormal: cut at k sd (of the log) either side
  bool cut_lower = false, cut_upper = false;  // normal, lognormal: lower / upper given (not from truncate)

  // mu and sigma of log X for a lognormal (from median, log_sd or from mean, sd).
  double log_mu() const;
  double log_sigma() const;
};

// Where a parameter's values lie for a distribution given without ends: (-inf, inf) for a
// normal, (0, inf) for a lognormal; with `truncate` = k, mean +- k sd (normal) or
// median exp(+-k log_sd) (lognormal).
double natural_lower(const Distribution& d);
double natural_upper(const Distribution& d);

}  // namespace pw
