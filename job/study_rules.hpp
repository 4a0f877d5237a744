// pipewalker/job/study_rules.hpp — the rules of the sampled studies' keys ([sensitivity],
// [uncertainty]; the RULE column of job/job_keys.hpp, see job/key_rules.hpp), their words and
// their TOML writers. Their readers are io/study_key_readers.hpp.
#pragma once

#include <string>
#include <vector>

#include "job/key_text.hpp"

namespace pw::rule {

// The name of a study output (job/study_output.hpp): "V_exact", "V", ...
struct OutputName {};
// Probability levels: an array of numbers in (0, 1), strictly increasing (quantiles).
struct Levels {};
// An array of finite numbers, strictly increasing (thresholds).
struct Increasing {};
// Sampled parameters with their distributions (job/distribution.hpp): [sensitivity] and
// [uncertainty] parameters (a [sweep]'s sampled axes are read the same way).
struct SampledKeys {};

std::string describe(OutputName);
std::string describe(Levels);
std::string describe(Increasing);
std::string describe(SampledKeys);

}  // namespace pw::rule

namespace pw {

OptText value_text(const std::string& s, rule::OutputName, TextMode = TextMode::Full);
// A sampled parameter's fields after its key, as a job writes them: "lower = A, upper = B" for a
// uniform one, "distribution = \"normal\", mean = M, sd = S, truncate = K" ... otherwise (the
// fields given, so the text parses back to the same parameter).
std::string distribution_fields(const BoundedParameter& p);
OptText value_text(const std::vector<double>& v, rule::Levels, TextMode = TextMode::Full);
OptText value_text(const std::vector<double>& v, rule::Increasing, TextMode = TextMode::Full);
OptText value_text(const std::vector<BoundedParameter>& v, rule::SampledKeys, TextMode = TextMode::Full);

}  // namespace pw
