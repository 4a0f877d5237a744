// pipewalker/io/study_parse.hpp — io/-internal: the job parser's hook for the tables of
// io/study_spec.hpp ([sweep] sampling / points / zip / bounded axes, [sensitivity]).
// io/job.cpp calls these for the keys they own; they throw InputError naming FILE:LINE:COL and
// the key.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include <toml++/toml.h>

#include "io/job.hpp"
#include "io/toml_read.hpp"

namespace pw::study {

// What the job parser lends: its fail (naming a place "FILE:LINE:COL: KEY" or "--set KEY"), and
// the directory relative paths in the job are resolved against.
struct Context {
  toml_read::Fail fail;
  std::string job_dir;
  std::string where(const toml::source_region& r, std::string_view key) const { return fail.where()(r, key); }
};

// One key handled here ("sweep.sampling", "sweep.points", "sweep.zip", "sensitivity.*"): the
// table of them is the one place they are defined; the job parser's known keys and
// `pipewalker keys` (io/job_keys.cpp) come from it.
struct Key {
  std::string_view key;
  std::string_view unit;       // "1" for counts and levels, "" when not a quantity
  std::string default_value;   // TOML text from the spec's initialiser; "" none (see description)
  std::string description;     // one line, with what is allowed
  void (*apply)(const Context& ctx, const std::string& key, const toml::node& value, Job& job);
};
std::span<const Key> keys();
bool owns_key(std::string_view key);

// " (did you mean 'gait.s'?)" for the numeric parameter key nearest a mistyped one, or ""
// (io/job.cpp: the job parser's own suggestion rule).
std::string nearest_parameter(std::string_view key);

// Applies one owned key to the job.
void apply_key(const Context& ctx, const std::string& key, const toml::node& value, Job& job);

// One [sweep] axes entry of the form { key, lower, upper } (a sampled axis).
BoundedParameter bounded_axis(const Context& ctx, const toml::table& t, const std::string& key_label,
                              const toml::node& where_node);

// Checks that the [sweep] parts fit together (grid axes with zip; bounded axes with sampling;
// points alone) and the [sensitivity] table is complete. Throws InputError.
void finish(const Context& ctx, Job& job);

}  // namespace pw::study
