// pipewalker/io/study_key_readers.hpp — io/-internal: the readers of the sampled studies' rules
// (job/study_rules.hpp) and of a sampled parameter with its distribution (job/distribution.hpp),
// beside io/key_readers.hpp's. Every problem names the place (FILE:LINE:COL of the field at
// fault, or --set KEY), the key and what was expected.
#pragma once

#include <string>
#include <vector>

#include "io/key_readers.hpp"
#include "job/study_rules.hpp"

namespace pw::key_read {

void read(const Context& c, const toml::node& n, std::string& field, rule::OutputName);
void read(const Context& c, const toml::node& n, std::vector<double>& field, rule::Levels);
void read(const Context& c, const toml::node& n, std::vector<double>& field, rule::Increasing);
void read(const Context& c, const toml::node& n, std::vector<BoundedParameter>& field, rule::SampledKeys);

// Whether an inline table of a [sweep] axis is a sampled parameter (has bounds or a distribution).
bool is_sampled_parameter(const toml::table& t);

// { key = K, lower = A, upper = B } (uniform), or { key = K, distribution = "normal" | "lognormal"
// | "triangular", ... } with that distribution's fields (job/distribution.hpp). `label` names it
// in messages ("sweep.axes[1]"), `at` is its place. Checks: the key takes any number between its
// bounds; sd, log_sd, median, truncate > 0, a lognormal's mean > 0; lower < upper; a
// triangular's mode in [lower, upper]; a cut holds some probability; and every value the
// distribution reaches is an allowed value of the key (a normal over a positive key must be cut).
BoundedParameter sampled_parameter(const Context& c, const toml::table& t, const std::string& label, const toml::node& at);

}  // namespace pw::key_read
