// pipewalker/job/distribution.cpp — see job/distribution.hpp.
#include "job/distribution.hpp"

#include <cmath>

namespace pw {

// log X ~ normal(mu, sigma): median exp(mu); from X's mean m and sd s,
// sigma^2 = log(1 + s^2/m^2), mu = log m - sigma^2/2.
double Distribution::log_sigma() const {
  if (std::isfinite(log_sd)) return log_sd;
  const double r = sd / mean;
  return std::sqrt(std::log1p(r * r));
}

double Distribution::log_mu() const {
  if (std::isfinite(median)) return std::log(median);
  const double s = log_sigma();
  return std::log(mean) - 0.5 * s * s;
}

double natural_lower(const Distribution& d) {
  const bool k = std::isfinite(d.truncate);
  switch (d.kind) {
    case DistributionKind::Normal: return k ? d.mean - d.truncate * d.sd : -INFINITY;
    case DistributionKind::Lognormal: return k ? std::exp(d.log_mu() - d.truncate * d.log_sigma()) : 0.0;
    default: return Distribution::kNone;  // uniform, triangular: given
  }
}

double natural_upper(const Distribution& d) {
  const bool k = std::isfinite(d.truncate);
  switch (d.kind) {
    case DistributionKind::Normal: return k ? d.mean + d.truncate * d.sd : INFINITY;
    case DistributionKind::Lognormal: return k ? std::exp(d.log_mu() + d.truncate * d.log_sigma()) : INFINITY;
    default: return Distribution::kNone;
  }
}

}  // namespace pw
