// pipewalker/job/key_text.hpp — a job key's value as TOML text, under its rule (job/key_rules.hpp).
//
// One writer per (field type, rule), used wherever the table (job/job_keys.hpp) is written back:
// each key's default (the field of a default Job), the resolved job as a job file that parses back
// to the same job, and the fingerprint (job/fingerprint.hpp). nullopt: the key has no value to
// write (an optional study part not given, an empty file name).
//
// Numbers are written in their shortest round-trip form ("0.95", "2.0": a float stays a float),
// so equal values give equal text.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/design.hpp"
#include "core/words.hpp"
#include "job/key_rules.hpp"
#include "job/optimize_spec.hpp"
#include "job/sweep_spec.hpp"

namespace pw {

// How much of a large value is written: all of it (the resolved job), or a digest where the
// value can be large (a point list's designs: their count and FNV-1a hash, for the fingerprint).
enum class TextMode { Full, Digest };

namespace toml_text {
std::string number(double v);         // shortest round-trip, always a TOML float ("2.0")
std::string quoted(std::string_view s);  // a TOML basic string, escaped
std::string key(std::string_view k);  // a TOML key: bare when it may be, else quoted ("gait.x2[1]")
}  // namespace toml_text

using OptText = std::optional<std::string>;

OptText value_text(const std::string& s, rule::Text, TextMode = TextMode::Full);
OptText value_text(const std::string& s, rule::NonEmptyText, TextMode = TextMode::Full);
template <class E>
  requires std::is_enum_v<E>
OptText value_text(E e, rule::Word, TextMode = TextMode::Full) {
  return toml_text::quoted(word(e));
}
template <class I>
  requires std::is_integral_v<I>
OptText value_text(I i, const auto& /*integer rule*/, TextMode = TextMode::Full) {
  return std::to_string(i);
}
OptText value_text(double v, const rule::Real&, TextMode = TextMode::Full);
OptText value_text(const Design& d, rule::Lift, TextMode = TextMode::Full);
OptText value_text(const SweepSpec& s, rule::SweepAxes, TextMode = TextMode::Full);
OptText value_text(const SweepSpec& s, rule::Sampling, TextMode = TextMode::Full);
OptText value_text(const SweepSpec& s, rule::Points, TextMode mode = TextMode::Full);
OptText value_text(const SweepSpec& s, rule::Zip, TextMode = TextMode::Full);
OptText value_text(const std::vector<OptimizeVariable>& v, rule::BoundedKeys, TextMode = TextMode::Full);
OptText value_text(const std::vector<BoundedParameter>& v, rule::BoundedKeys, TextMode = TextMode::Full);
OptText value_text(const OptimizeSpec& o, rule::Starts, TextMode = TextMode::Full);

// The rule of a key in words, knowing its field: a Word rule lists the enum's words.
template <class F, class R>
std::string describe_value(const F&, const R& r) {
  return describe(r);  // found in pw::rule by argument-dependent lookup: rules declared anywhere (job/study_rules.hpp)
}
template <class E>
  requires std::is_enum_v<E>
std::string describe_value(const E&, rule::Word) {
  std::string s = "one of ";
  const auto w = words<E>();
  for (std::size_t i = 0; i < w.size(); ++i) s += (i ? ", " : "") + toml_text::quoted(w[i]);
  return s;
}

}  // namespace pw
