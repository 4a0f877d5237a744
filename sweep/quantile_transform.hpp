// pipewalker/sweep/quantile_transform.hpp — unit points onto the parameters' distributions
// (job/distribution.hpp): each coordinate u in [0,1) of a Sobol / LHS / random point (or a
// Morris grid level) becomes x = F^-1(u), F the parameter's distribution function, so a
// stratified set stays stratified in probability (every stratum of u is one of equal probability).
//
// Uniform on [lower, upper]: lower + u (upper - lower), kept inside (sweep/sampling.hpp's
// map_to_bounds, bit for bit as before distributions). Otherwise Boost.Math's quantile of the
// normal, lognormal (log X normal(mu, sigma)) or triangular distribution, cut to [lower, upper]:
//     x = F^-1(F(lower) + u (F(upper) - F(lower)))       (the cut distribution's quantile),
// computed from the upper tail's complement where that is more accurate, with P kept in
// [2^-54, 1 - 2^-53] on an uncut side (a point at u = 0 lands 8.3 sd out, not at -inf), and x
// kept inside [lower, upper] against rounding.
#pragma once

#include "job/sweep_spec.hpp"

namespace pw {

// x = F^-1(u) for the parameter's distribution (see above); u in [0, 1].
double quantile_of(const BoundedParameter& p, double u);

// The parameter's distribution function F(x) (uniform: (x - lower) / (upper - lower)), cut to
// [lower, upper]: 0 below, 1 above.
double cdf_of(const BoundedParameter& p, double x);

// Mean and standard deviation of the (cut) distribution, for tests and reports.
double mean_of(const BoundedParameter& p);
double sd_of(const BoundedParameter& p);

// Morris levels k / (p - 1), k = 0 .. p-1, for a parameter that is not uniform: the centres of p
// strata of equal probability, (k + 1/2) / p, so an uncut normal has finite levels. Uniform
// parameters keep the grid's levels (their bounds included).
double morris_level(const BoundedParameter& p, double grid_u, int levels);

}  // namespace pw
