// pipewalker/sweep/sampling.hpp — points in the unit cube [0,1)^d for sampled studies, and
// their mapping onto parameter bounds.
//
// Every point set is a pure function of (method, n, d, seed, scramble): it is generated up
// front, in one thread, from counter-based random numbers (SplitMix64 of seed, stream and
// counter; no std:: distribution, whose output is implementation-defined), so a run, a resume,
// every -j and every shard see the same doubles.
//
//  * sobol:  Boost.Random's boost::random::sobol (Joe-Kuo direction numbers, 64-bit, Gray-code
//            order). Boost starts at the sequence's second point (0.5, ..., 0.5): the all-zero
//            first point is skipped. Scrambling (SobolScramble): "none" gives Boost's points
//            exactly; "shift" (the default) XORs every coordinate's 64-bit integer with a seeded
//            random 64-bit word per dimension: a random digital shift (Owen 2003, sec. 3.2 of
//            "Quasi-Monte Carlo sampling"), which keeps every (t,m,s)-net property of the
//            sequence (so a power-of-two n stays perfectly stratified in each elementary
//            interval) while making the points uniformly distributed, hence estimates unbiased
//            and independent seeds give independent replicates. Point i then depends only on i
//            and the seed. Not a full Owen (nested uniform) scramble.
//  * lhs:    Latin hypercube: in each dimension j a seeded pseudo-random permutation pi_j of
//            0..n-1 (lhs_stratum: a keyed Feistel network with cycle walking, O(1) memory, any
//            pi_j(i) without the others); u_ij = (pi_j(i) + U_ij) / n with U_ij uniform in [0,1).
//            Each of the n strata [k/n, (k+1)/n) of every dimension holds exactly one point.
//            (Until issue 22 pi_j was a Fisher-Yates shuffle held whole: lhs points differ from
//            those of earlier versions; sobol and random points are the same doubles.)
//
// Every method also gives any range of rows on its own (unit_points_block), the same doubles as
// the whole set's rows: a sampled sweep generates each chunk's points when it computes it.
//  * random: u_ij uniform in [0,1), a function of (seed, i, j) only.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "job/sweep_spec.hpp"

namespace pw {

// SplitMix64 finaliser of (seed, stream, counter): a 64-bit word, statistically independent
// across its arguments.
std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);
// Uniform double in [0,1) with 53 random bits from counter_hash.
double counter_uniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter);
// Uniform integer in [0, bound) (bound >= 1), unbiased (Lemire's rejection), from the counter
// stream (seed, stream); `counter` is advanced past the words used.
std::uint64_t counter_below(std::uint64_t seed, std::uint64_t stream, std::uint64_t& counter, std::uint64_t bound);

// n points in [0,1)^d, row-major: point i is row i, shape (n, d).
std::vector<double> unit_points(SamplingMethod method, std::uint64_t n, std::size_t d, std::uint64_t seed,
                                SobolScramble scramble = SobolScramble::Shift);

// Rows begin .. begin+count-1 of unit_points(method, n, d, seed, scramble), into out (count, d)
// row-major, without generating the rows before: Sobol seeks with Boost's discard (O(d log begin):
// the Gray code of the index), random and lhs are per-index functions.
void unit_points_block(SamplingMethod method, std::uint64_t n, std::size_t d, std::uint64_t seed,
                       SobolScramble scramble, std::uint64_t begin, std::uint64_t count, double* out);

// pi_j(i) of the Latin hypercube: a keyed pseudo-random permutation of 0..n-1 (n >= 1) per
// (seed, dimension), i < n. O(1) memory, about 4 Feistel evaluations of 4 rounds per call.
std::uint64_t lhs_stratum(std::uint64_t n, std::uint64_t seed, std::size_t dimension, std::uint64_t i);

// The Sobol points alone (see above); for the Saltelli design too.
std::vector<double> sobol_points(std::uint64_t n, std::size_t d, std::uint64_t seed, SobolScramble scramble);

// u in [0,1] onto [lower, upper]: lower + u (upper - lower), clamped into [lower, upper] against
// rounding, so a point never leaves its bounds.
double map_to_bounds(double u, double lower, double upper);

}  // namespace pw
