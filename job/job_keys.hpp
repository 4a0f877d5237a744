// pipewalker/job/job_keys.hpp — the table of job keys: every key a job file, --set or Python's
// pw.Job(set=...) can name, apart from the design's numeric parameters (core/parameters.hpp,
// which are keys too and come first in every listing).
//
// One row per key, written once here and expanded everywhere (as MuJoCo's mjxmacro.h):
//     X(KEY, FIELD, UNIT, RULE, TEXT)
//   KEY    the key as a job file writes it ("output.best" is `best` in [output]);
//   FIELD  the member of pw::Job that holds it; its initialiser is the key's default;
//   UNIT   SI unit, "1" for counts, "" when the value is not a quantity;
//   RULE   what values it takes (job/key_rules.hpp), parenthesised when it has arguments;
//   TEXT   one line for `pipewalker keys`, pw.keys() and docs/KEYS.md (the rule's words follow).
// Expansions: io/job_parse.cpp reads each key's TOML value into its field under its rule;
// job/keys.cpp lists the keys with their defaults, writes a resolved job back as TOML text and
// makes the fingerprint from it; docs/KEYS.md is `pipewalker keys --markdown`.
//
// A new key: a field in the spec (job/*_spec.hpp) with its default, one row here. A new rule: a
// type in job/key_rules.hpp, its reader (io/key_readers.cpp) and writer (job/key_text.cpp).
#pragma once

#include "job/key_rules.hpp"
#include "job/uncertainty_keys.hpp"
#include "job/question_keys.hpp"
#include "job/scenario_keys.hpp"

// clang-format off
#define PW_JOB_KEYS(X)                                                                                          \
  X("title", title, "", rule::Text{}, "free text naming the job (stored in outputs)")                           \
  X("gait.lift", design, "m", rule::Lift{},                                                                      \
    "swing height Delta (3.11): a number, or \"min\" (0.5 min(h - l1, h - l2), the default: docs/MODEL.md's "    \
    "correction) or \"max\" (0.5 max(h - l1, h - l2), as printed)")                                              \
  X("solver.kappa", design.solver.kappa, "", rule::Word{},                                                       \
    "kappa1 of (4.10): \"quarter\" (1/4, the paper's tables) or \"minmax\" (minimising the largest normal force)") \
  X("solver.mode", design.solver.mode, "", rule::Word{},                                                         \
    "how V is found: \"exact\" (closed-form first roots) or \"scan\" (the paper's scan over v = dv, 2 dv, ...)") \
  X("sweep.axes", sweep, "", rule::SweepAxes{},                                                                  \
    "the grid: { key = K, values = [...] } or { key = K, from = A, to = B, step = D }, the Cartesian product, "  \
    "last axis fastest; with sampling, { key = K, lower = A, upper = B } or { key = K, distribution = D, ... } as "  \
    "sensitivity.parameters")                                       \
  X("sweep.sampling", sweep, "", rule::Sampling{},                                                               \
    "a sampled set instead of a grid, over the axes' bounds")                                                    \
  X("sweep.points", sweep, "", rule::Points{}, "a list of designs instead of a grid")                           \
  X("sweep.zip", sweep, "", rule::Zip{},                                                                         \
    "axes that vary together, one more grid dimension after the axes")                                          \
  X("output.file", output.file, "", rule::NonEmptyText{}, "output HDF5 file (default results/<job file stem>.h5)") \
  X("output.trajectories", output.trajectories, "", rule::Word{}, "which steps a sweep stores")                 \
  X("output.best", output.best, "1", (rule::Integer{1, 1 << 30}),                                               \
    "K for trajectories = \"best\": the K designs of highest V")                                                 \
  X("output.precision", output.precision, "", rule::Word{},                                                      \
    "stored trajectory values (float64: bit for bit as simulate; float32: half the size, rounded)")             \
  X("output.compression", output.compression, "", rule::Word{},                                                  \
    "trajectory chunks (gzip: any HDF5 reader; lz4: faster, needs the H5Z-LZ4 plugin to read)")                 \
  X("optimize.method", optimize.method, "", rule::Word{}, "NLopt's local derivative-free method")               \
  X("optimize.variables", optimize.variables, "", rule::BoundedKeys{}, "the variables, with their bounds")      \
  X("optimize.best", optimize.best, "1", (rule::Integer{1, 1 << 30}),                                           \
    "starts taken from a sweep file (--from): its best K designs")                                               \
  X("optimize.starts", optimize, "", rule::Starts{}, "listed start points")                                        \
  X("optimize.xtol_rel", optimize.xtol_rel, "1", (rule::Real{0}), "NLopt's relative tolerance on the variables") \
  X("optimize.ftol_rel", optimize.ftol_rel, "1", (rule::Real{0}), "NLopt's relative tolerance on the objective") \
  X("optimize.max_evaluations", optimize.max_evaluations, "1", (rule::Integer{1, 1 << 30}),                    \
    "evaluations per start, at most")                                                                            \
  X("sensitivity.method", sensitivity.method, "", rule::Word{},                                                  \
    "pipewalker sensitivity: sobol (Saltelli sampling, first-order S1 and total ST indices) or morris "          \
    "(elementary effects mu*, mu, sigma)")                                                                       \
  X("sensitivity.n", sensitivity.n, "1", (rule::Integer{2, 10'000'000}),                                        \
    "sobol: base samples N (N (d + 2) designs); morris: trajectories r (r (d + 1) designs)")                    \
  X("sensitivity.seed", sensitivity.seed, "1", rule::Integer{}, "seed of the samples and of the bootstrap")     \
  X("sensitivity.bootstrap", sensitivity.bootstrap, "1", (rule::ZeroOrInteger{2, 1'000'000}),                   \
    "bootstrap resamples for the confidence intervals (0: no intervals)")                                        \
  X("sensitivity.confidence", sensitivity.confidence, "1", (rule::Real{0, 1, true, true}),                      \
    "level of the confidence intervals")                                                                         \
  X("sensitivity.levels", sensitivity.levels, "1", (rule::EvenInteger{2, 1000}), "morris: grid levels p")       \
  X("sensitivity.scramble", sensitivity.scramble, "", rule::Word{}, "sobol: scrambling of the Sobol sequence")  \
  X("sensitivity.output", sensitivity.output, "", rule::OutputName{},                                            \
    "what is analysed: V (designs that cannot walk count 0; V_exact rounded down to solver.dv, so it takes "   \
    "only a few values where V_exact varies by less than a few dv, as near an optimum: choose V_exact there), " \
    "V_exact, V_feasible, V_exact_feasible (walking designs only), feasible (the 0/1 indicator of a walking " \
    "design), or an expression of outputs and keys (as optimize.objective)")                                      \
  X("sensitivity.parameters", sensitivity.parameters, "", rule::SampledKeys{},                                  \
    "the parameters analysed, over numeric keys that take any number, each with its distribution (required, "  \
    "unless the job has [uncertainty] parameters: then the same inputs)")                                       \
  PW_UNCERTAINTY_KEYS(X)                                                                                         \
  PW_QUESTION_KEYS(X)                                                                                            \
  PW_SCENARIO_KEYS(X)

// The study tables whose presence (a [table] or any of its keys) is a field of the job:
//     T(TABLE, FIELD)
#define PW_JOB_TABLES(T)            \
  T("optimize", optimize.present)   \
  T("sensitivity", sensitivity.present) \
  T("uncertainty", uncertainty.present) \
  T("scenarios", scenarios.present) \
  PW_QUESTION_TABLES(T)
// clang-format on
