// pipewalker/sweep/sensitivity.hpp — global sensitivity analysis over matrices of samples and
// vectors of outputs: Saltelli's design with Sobol indices, Morris's elementary effects.
// It knows nothing of the robot: samples live in the unit cube [0,1]^d, outputs are doubles.
//
// Sobol indices (variance based), for f over d independent uniform inputs:
//   design (Saltelli 2002/2010, no second order): two independent (n, d) matrices A and B (the
//   first and last d columns of a 2d-dimensional Sobol set) and, for each i, A_B^i = A with
//   column i taken from B. Rows are stored in blocks of d + 2 per base sample j — A_j,
//   A_B^1_j .. A_B^d_j, B_j — SALib's order, n (d + 2) rows in all.
//   m, V = mean and Var(f) over the 2n values f(A), f(B) (population variance, as SALib);
//   S1_i = mean_j (f(B)_j - m) (f(A_B^i)_j - f(A)_j) / V    (Saltelli et al. 2010, Table 2 (b),
//          on the centred output: f(B) alone multiplies the difference's sampling error by the
//          mean, so an output far from 0 that varies little (V near an optimum, 10^6 + Ishigami)
//          gave any index; SALib centres for the same reason);
//   ST_i = mean_j (f(A)_j - f(A_B^i)_j)^2 / (2 V)          (Jansen 1999; Saltelli 2010 (f);
//          differences only, so unchanged by centring).
// Inputs with other distributions than uniform enter through the points: the unit points are
// mapped onto the distributions (sweep/quantile_transform.hpp) before f is evaluated, and the
// indices are those of f under those distributions.
// Confidence intervals: `bootstrap` resamples of the n base samples (with replacement, seeded);
// half-width z_{(1+c)/2} times the resamples' standard deviation (SALib's convention).
//
// Morris elementary effects (Morris 1991; Campolongo et al. 2007 for mu*): r trajectories of
// d + 1 points on a p-level grid {0, 1/(p-1), .., 1}; each step moves one coordinate by
// +-Delta, Delta = p / (2 (p - 1)), in a random order. EE_i = (f(x') - f(x)) / (x'_i - x_i) in
// unit-cube coordinates (the grid's; a parameter that is not uniform takes its quantiles at the
// centres of p equal-probability strata, sweep/quantile_transform.hpp); mu = mean EE_i, mu* = mean |EE_i|, sigma = standard deviation of EE_i
// (n - 1 in the denominator), and a bootstrap interval for mu*.
//
// Outputs may hold NaN ("no value", e.g. V of an infeasible design under V_feasible): a Sobol
// base sample with a NaN anywhere in its block, and an elementary effect with a NaN at either
// end, are left out; the indices are then those of f restricted to where it is defined.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "job/sweep_spec.hpp"

namespace pw {

// ---- Sobol / Saltelli ------------------------------------------------------------------------

// Rows (n (d + 2), d), row-major, in [0,1)^d; see above for the order.
std::vector<double> saltelli_design(std::uint64_t n, std::size_t d, std::uint64_t seed,
                                    SobolScramble scramble = SobolScramble::Shift);

struct SobolIndices {
  std::vector<double> S1, S1_conf, ST, ST_conf;  // (d) each; conf: half-widths
  double variance = 0;       // V of the output
  double mean = 0;           // mean over f(A), f(B)
  std::uint64_t used = 0;    // base samples used (blocks without NaN)
};

// y: outputs of saltelli_design's rows, (n (d + 2)). Throws std::invalid_argument when the
// sizes disagree, fewer than 2 blocks are usable, or the output is constant (its sd at most
// 1e-13 of its mean: floating-point rounding).
SobolIndices sobol_indices(std::span<const double> y, std::size_t d, int bootstrap, std::uint64_t seed,
                           double confidence = 0.95);

// ---- Morris ----------------------------------------------------------------------------------

// Rows (r (d + 1), d), row-major, trajectory t in rows t (d + 1) .. t (d + 1) + d; coordinates
// on the grid k / (p - 1). levels p even, >= 2.
std::vector<double> morris_design(std::uint64_t r, std::size_t d, int levels, std::uint64_t seed);

struct MorrisIndices {
  std::vector<double> mu, mu_star, sigma, mu_star_conf;  // (d) each
  std::vector<std::uint64_t> effects;                      // (d) elementary effects used
};

// x: the rows of morris_design (r (d + 1), d); y their outputs (r (d + 1)).
MorrisIndices morris_indices(std::span<const double> x, std::span<const double> y, std::size_t d, int bootstrap,
                             std::uint64_t seed, double confidence = 0.95);

// z with P(|Z| <= z) = confidence for a standard normal Z.
double normal_half_width(double confidence);

}  // namespace pw
