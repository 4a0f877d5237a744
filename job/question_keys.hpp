// pipewalker/job/question_keys.hpp — the key table's rows for design questions beyond the fastest
// design: [define] (derived quantities), [optimize]'s objective and constraints, [pareto]
// (trade-off fronts). Rows as in job/job_keys.hpp (X(KEY, FIELD, UNIT, RULE, TEXT)); PW_JOB_KEYS
// and PW_JOB_TABLES expand these lists with one line each.
#pragma once

#include "job/key_rules.hpp"  // with job/question_rules.hpp


// clang-format off
#define PW_QUESTION_KEYS(X)                                                                                       \
  X("define", define, "", rule::Define{},                                                                          \
    "user variables (NAME = number: the key define.NAME, usable wherever a key is) and keys derived from others " \
    "(KEY = \"expression\" over full key names, e.g. \"drives.hip.current_torque\" = \"43 * define.motor\"; a "  \
    "string at the key's own place is the same), evaluated per design after defaults, --set and sweep values")    \
  X("optimize.objective", optimize.objective, "", rule::Expr{},                                               \
    "what is optimised: an output (V_exact, V, feasible, status, ...) or an expression of outputs and keys")      \
  X("optimize.sense", optimize.objective.sense, "", rule::Word{}, "maximize or minimize the objective")            \
  X("optimize.constraints", optimize.constraints, "", rule::Constraints{},                                          \
    "constraints on outputs and keys (COBYLA natively, the other methods through NLopt's augmented Lagrangian)")  \
  X("pareto.objectives", pareto, "", rule::Objectives{},                                                           \
    "pipewalker pareto: the objectives whose trade-off front is sought (2 or 3)")                                 \
  X("pareto.variables", pareto.variables, "", rule::BoundedKeys{}, "the variables, with their bounds")             \
  X("pareto.constraints", pareto.constraints, "", rule::Constraints{},                                              \
    "constraints on outputs and keys (designs that break one rank behind every design that keeps them all)")      \
  X("pareto.method", pareto.method, "", rule::Word{},                                                               \
    "pagmo2's algorithm: nsga2 (NSGA-II), moead (MOEA/D, DE variant) or nspso (non-dominated sorting PSO)")       \
  X("pareto.population", pareto.population, "1", (rule::Integer{8, 100'000}),                                     \
    "designs per generation (nsga2: a multiple of 4)")                                                             \
  X("pareto.generations", pareto.generations, "1", (rule::Integer{1, 1'000'000}), "generations evolved")           \
  X("pareto.seed", pareto.seed, "1", rule::Integer{}, "seed of the first population and of the algorithm")        \
  X("pareto.reference", pareto, "", rule::Reals{},                                                                 \
    "hypervolume reference point, one value per objective (default: the first generation's worst values, "       \
    "moved out by 10 % of their range)")

#define PW_QUESTION_TABLES(T) T("pareto", pareto.present)
// clang-format on
