// pipewalker/job/uncertainty_keys.hpp — the rows of the key table (job/job_keys.hpp) for
// [uncertainty], expanded into PW_JOB_KEYS with the same columns: X(KEY, FIELD, UNIT, RULE, TEXT).
#pragma once

#include <cstdint>

#include "job/key_rules.hpp"
#include "job/study_rules.hpp"
#include "job/sweep_spec.hpp"

// clang-format off
#define PW_UNCERTAINTY_KEYS(X)                                                                                 \
  X("uncertainty.method", uncertainty.method, "", rule::Word{},                                                \
    "pipewalker uncertainty: how the designs are sampled from the parameters' distributions (sobol: "          \
    "scrambled Sobol points, lhs: Latin hypercube, random: independent draws)")                                \
  X("uncertainty.n", uncertainty.n, "1", (rule::Integer{2, std::int64_t(kMaxSampledPoints)}),                 \
    "designs sampled (sobol: a power of two keeps the points stratified)")                                     \
  X("uncertainty.seed", uncertainty.seed, "1", rule::Integer{}, "seed of the samples")                          \
  X("uncertainty.scramble", uncertainty.scramble, "", rule::Word{}, "sobol: scrambling of the Sobol sequence")  \
  X("uncertainty.output", uncertainty.output, "", rule::OutputName{},                                          \
    "what is analysed: V_exact (designs that cannot walk count 0), V (V_exact rounded down to solver.dv), "    \
    "V_feasible, V_exact_feasible (walking designs only), feasible (1 for a walking design, 0 otherwise), "   \
    "or an expression of outputs and keys (\"V_exact / define.motor\")")                                          \
  X("uncertainty.quantiles", uncertainty.quantiles, "1", rule::Levels{},                                        \
    "quantile levels of the output reported, each with its interval (exact bootstrap of the order statistic)") \
  X("uncertainty.thresholds", uncertainty.thresholds, "", rule::Increasing{},                                   \
    "P(output >= t) reported for each t, in the output's unit, with its Wilson interval")                      \
  X("uncertainty.confidence", uncertainty.confidence, "1", (rule::Real{0, 1, true, true}),                      \
    "level of the intervals")                                                                                  \
  X("uncertainty.parameters", uncertainty.parameters, "", rule::SampledKeys{},                                  \
    "the uncertain inputs (required), over numeric keys that take any number, each with its distribution")
// clang-format on
