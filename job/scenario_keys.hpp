// pipewalker/job/scenario_keys.hpp — the [scenarios] rows of the key table (job/job_keys.hpp
// expands PW_SCENARIO_KEYS into PW_JOB_KEYS), their rules, and the rules' words and TOML text.
//
// The three keys take the [sweep] table's forms (axes, zip, points) and are read and written by
// the sweep's readers and writers (io/scenario_readers.cpp, job/scenario_keys.cpp); their own
// rule types only add what a scenario may not be (sampled) and where each key was given.
#pragma once

#include <string>

#include "job/key_text.hpp"
#include "job/scenario_spec.hpp"

namespace pw::rule {

// [scenarios] axes: grid axes { key, values } / { key, from, to, step } (never { key, lower, upper }).
struct ScenarioAxes {};
// [scenarios] zip: axes { key, values } of one length that vary together.
struct ScenarioZip {};
// [scenarios] points: a CSV file next to the job, or an inline list of scenarios.
struct ScenarioPoints {};

std::string describe(ScenarioAxes);
std::string describe(ScenarioZip);
std::string describe(ScenarioPoints);

}  // namespace pw::rule

namespace pw {

OptText value_text(const ScenarioSpec& s, rule::ScenarioAxes, TextMode mode = TextMode::Full);
OptText value_text(const ScenarioSpec& s, rule::ScenarioZip, TextMode mode = TextMode::Full);
OptText value_text(const ScenarioSpec& s, rule::ScenarioPoints, TextMode mode = TextMode::Full);
// The rules in words (chosen over key_text.hpp's template, which sees only job/key_rules.hpp's).
inline std::string describe_value(const ScenarioSpec&, rule::ScenarioAxes r) { return rule::describe(r); }
inline std::string describe_value(const ScenarioSpec&, rule::ScenarioZip r) { return rule::describe(r); }
inline std::string describe_value(const ScenarioSpec&, rule::ScenarioPoints r) { return rule::describe(r); }

}  // namespace pw

// X(KEY, FIELD, UNIT, RULE, TEXT), as PW_JOB_KEYS (job/job_keys.hpp).
// clang-format off
#define PW_SCENARIO_KEYS(X)                                                                                       \
  X("scenarios.axes", scenarios, "", rule::ScenarioAxes{},                                                       \
    "operating conditions every design must meet, as a grid of { key = K, values = [...] } or { key = K, "      \
    "from = A, to = B, step = D } (last axis fastest) over numeric keys the study does not vary "                \
    "(pipe.inclination, pipe.roll, pipe.radius, env.mu, mass.m, ...; no solver.* key): each design is "          \
    "evaluated in every scenario and its V, V_exact, status and binding limit are its worst scenario's")         \
  X("scenarios.zip", scenarios, "", rule::ScenarioZip{},                                                         \
    "scenario keys that vary together, one more grid dimension after the axes")                                  \
  X("scenarios.points", scenarios, "", rule::ScenarioPoints{},                                                   \
    "a list of scenarios instead of a grid: a CSV file next to the job (header naming the keys), or "            \
    "[ { pipe.inclination = 0.0, pipe.roll = 0.0 }, ... ]")
// clang-format on
