// pipewalker/io/key_readers.hpp — io/-internal: one TOML value into one job key's field, under the
// key's rule (job/key_rules.hpp). io/job_parse.cpp expands the key table (job/job_keys.hpp) into
// calls of these, one overload per (field type, rule). Every reader checks what its rule says and
// throws InputError naming the place (FILE:LINE:COL or --set KEY) and the key.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <toml++/toml.h>

#include "io/toml_read.hpp"
#include "job/job.hpp"
#include "job/key_rules.hpp"
#include "job/key_text.hpp"

namespace pw::key_read {

struct Context {
  const toml_read::Fail& fail;  // names the place "FILE:LINE:COL: KEY" or "--set KEY"
  std::string key;              // the key being read
  std::string job_dir;          // relative paths in the job resolve against it
  std::string where(const toml::source_region& r, std::string_view name) const { return fail.where()(r, name); }
};

void read(const Context& c, const toml::node& n, std::string& field, rule::Text);
void read(const Context& c, const toml::node& n, std::string& field, rule::NonEmptyText);

template <class E>
  requires std::is_enum_v<E>
void read(const Context& c, const toml::node& n, E& field, rule::Word) {
  field = toml_read::word<E>(c.fail, n, c.key, words<E>());
}

// Integers under their rules, into any integer field (the range is checked before narrowing).
std::int64_t integer(const Context& c, const toml::node& n, const rule::Integer& r);
std::int64_t integer(const Context& c, const toml::node& n, const rule::EvenInteger& r);
std::int64_t integer(const Context& c, const toml::node& n, const rule::ZeroOrInteger& r);
template <class I, class R>
  requires std::is_integral_v<I> &&
           (std::is_same_v<R, rule::Integer> || std::is_same_v<R, rule::EvenInteger> || std::is_same_v<R, rule::ZeroOrInteger>)
void read(const Context& c, const toml::node& n, I& field, const R& r) {
  field = static_cast<I>(integer(c, n, r));
}

void read(const Context& c, const toml::node& n, double& field, const rule::Real& r);
void read(const Context& c, const toml::node& n, Design& field, rule::Lift);
void read(const Context& c, const toml::node& n, SweepSpec& field, rule::SweepAxes);
void read(const Context& c, const toml::node& n, SweepSpec& field, rule::Sampling);
void read(const Context& c, const toml::node& n, SweepSpec& field, rule::Points);
void read(const Context& c, const toml::node& n, SweepSpec& field, rule::Zip);
void read(const Context& c, const toml::node& n, std::vector<OptimizeVariable>& field, rule::BoundedKeys);
void read(const Context& c, const toml::node& n, std::vector<BoundedParameter>& field, rule::BoundedKeys);
void read(const Context& c, const toml::node& n, OptimizeSpec& field, rule::Starts);

// Why `key` cannot be a sweep axis or an optimisation variable (a job key that does not take a
// number, or an unknown key with the nearest ones), for messages.
std::string not_numeric_parameter(std::string_view key);
// " (did you mean 'gait.s'?)" for the numeric parameter key nearest a mistyped one, or "".
std::string nearest_parameter(std::string_view key);
// "(did you mean 'robot.l1'? expected one of robot.a, robot.b, ...)"; for a table, the suggestion
// is a table.
std::string unknown_key_hint(std::string_view key, bool table = false);

}  // namespace pw::key_read
