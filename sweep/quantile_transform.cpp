// pipewalker/sweep/quantile_transform.cpp — see sweep/quantile_transform.hpp.
#include "sweep/quantile_transform.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/triangular.hpp>

#include "sweep/sampling.hpp"

namespace pw {
namespace {

const boost::math::normal kStandard;
constexpr double kTail = 0x1p-54;  // the least probability left beyond a sampled point, either side

double clamp_into(double x, const BoundedParameter& p) { return x < p.lower ? p.lower : x > p.upper ? p.upper : x; }

// A normal or lognormal as a standard normal Z: X = g^-1(mu + sigma Z), g = log for a lognormal.
struct Gaussian {
  bool log = false;
  double mu = 0, sigma = 1;
  double za = -INFINITY, zb = INFINITY;  // the cut in z
  explicit Gaussian(const BoundedParameter& p) {
    const Distribution& d = p.distribution;
    log = d.kind == DistributionKind::Lognormal;
    mu = log ? d.log_mu() : d.mean;
    sigma = log ? d.log_sigma() : d.sd;
    za = z(p.lower);
    zb = z(p.upper);
  }
  double z(double x) const {
    if (log) return x > 0 ? (std::log(x) - mu) / sigma : -INFINITY;
    return (x - mu) / sigma;
  }
  double x(double zz) const { return log ? std::exp(mu + sigma * zz) : mu + sigma * zz; }
  static double Phi(double zz) { return std::isfinite(zz) ? boost::math::cdf(kStandard, zz) : zz > 0 ? 1.0 : 0.0; }
  static double Q(double zz) {  // 1 - Phi, accurate in the upper tail
    return std::isfinite(zz) ? boost::math::cdf(boost::math::complement(kStandard, zz)) : zz > 0 ? 0.0 : 1.0;
  }
  static double phi(double zz) { return std::isfinite(zz) ? boost::math::pdf(kStandard, zz) : 0.0; }
};

}  // namespace

double quantile_of(const BoundedParameter& p, double u) {
  const Distribution& d = p.distribution;
  switch (d.kind) {
    case DistributionKind::Uniform: return map_to_bounds(u, p.lower, p.upper);
    case DistributionKind::Triangular: {
      const boost::math::triangular_distribution<double> t(p.lower, d.mode, p.upper);
      return clamp_into(boost::math::quantile(t, std::clamp(u, 0.0, 1.0)), p);
    }
    case DistributionKind::Normal:
    case DistributionKind::Lognormal: break;
  }
  const Gaussian g(p);
  double z;
  if (g.za > 0) {  // the cut lies in the upper tail: work with upper-tail probabilities
    const double qa = Gaussian::Q(g.za), qb = Gaussian::Q(g.zb);
    const double q = std::clamp(qa - u * (qa - qb), kTail, 1.0 - 0x1p-53);
    z = boost::math::quantile(boost::math::complement(kStandard, q));
  } else {
    const double fa = Gaussian::Phi(g.za), fb = Gaussian::Phi(g.zb);
    const double P = std::clamp(fa + u * (fb - fa), kTail, 1.0 - 0x1p-53);
    z = boost::math::quantile(kStandard, P);
  }
  return clamp_into(g.x(z), p);
}

double cdf_of(const BoundedParameter& p, double x) {
  if (x <= p.lower) return 0.0;
  if (x >= p.upper) return 1.0;
  const Distribution& d = p.distribution;
  switch (d.kind) {
    case DistributionKind::Uniform: return (x - p.lower) / (p.upper - p.lower);
    case DistributionKind::Triangular:
      return boost::math::cdf(boost::math::triangular_distribution<double>(p.lower, d.mode, p.upper), x);
    case DistributionKind::Normal:
    case DistributionKind::Lognormal: break;
  }
  const Gaussian g(p);
  const double fa = Gaussian::Phi(g.za), fb = Gaussian::Phi(g.zb);
  return (Gaussian::Phi(g.z(x)) - fa) / (fb - fa);
}

// Truncated normal (Johnson, Kotz, Balakrishnan 1994, sec. 10.1): with alpha, beta the cut in z
// and Z = Phi(beta) - Phi(alpha), E Z_cut = (phi(alpha) - phi(beta)) / Z and
// Var Z_cut = 1 + (alpha phi(alpha) - beta phi(beta)) / Z - (E Z_cut)^2. Truncated lognormal:
// E X^k = exp(k mu + k^2 sigma^2 / 2) (Phi(beta - k sigma) - Phi(alpha - k sigma)) / Z.
double mean_of(const BoundedParameter& p) {
  const Distribution& d = p.distribution;
  if (d.kind == DistributionKind::Uniform) return 0.5 * (p.lower + p.upper);
  if (d.kind == DistributionKind::Triangular)
    return boost::math::mean(boost::math::triangular_distribution<double>(p.lower, d.mode, p.upper));
  const Gaussian g(p);
  const double Z = Gaussian::Phi(g.zb) - Gaussian::Phi(g.za);
  if (!g.log) return g.mu + g.sigma * (Gaussian::phi(g.za) - Gaussian::phi(g.zb)) / Z;
  const double s = g.sigma;
  return std::exp(g.mu + 0.5 * s * s) * (Gaussian::Phi(g.zb - s) - Gaussian::Phi(g.za - s)) / Z;
}

double sd_of(const BoundedParameter& p) {
  const Distribution& d = p.distribution;
  if (d.kind == DistributionKind::Uniform) return (p.upper - p.lower) / std::sqrt(12.0);
  if (d.kind == DistributionKind::Triangular)
    return boost::math::standard_deviation(boost::math::triangular_distribution<double>(p.lower, d.mode, p.upper));
  const Gaussian g(p);
  const double Z = Gaussian::Phi(g.zb) - Gaussian::Phi(g.za);
  if (!g.log) {
    auto zphi = [](double z) { return std::isfinite(z) ? z * Gaussian::phi(z) : 0.0; };
    const double m = (Gaussian::phi(g.za) - Gaussian::phi(g.zb)) / Z;
    return g.sigma * std::sqrt(1 + (zphi(g.za) - zphi(g.zb)) / Z - m * m);
  }
  const double s = g.sigma, m1 = mean_of(p);
  const double m2 = std::exp(2 * g.mu + 2 * s * s) * (Gaussian::Phi(g.zb - 2 * s) - Gaussian::Phi(g.za - 2 * s)) / Z;
  return std::sqrt(std::max(0.0, m2 - m1 * m1));
}

double morris_level(const BoundedParameter& p, double grid_u, int levels) {
  if (p.distribution.kind == DistributionKind::Uniform) return grid_u;
  if (levels < 2) throw std::invalid_argument("morris_level: levels must be >= 2");
  const double k = std::round(grid_u * double(levels - 1));
  return (k + 0.5) / double(levels);
}

}  // namespace pw
