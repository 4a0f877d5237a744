// pipewalker/io/toml_read.hpp — io/-internal: typed readers of one TOML value (toml++), shared by
// the job parser (io/job.cpp) and the study tables' parser (io/study_spec.cpp), so both say the
// same words for the same mistake ("expected a number, got a string \"x\"").
//
// Every reader takes the parser's Fail: it names the place (FILE:LINE:COL, or --set KEY for an
// override) and the key, then says what was expected; it throws pw::InputError.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "core/parameters.hpp"

namespace pw::toml_read {

// How a parser names a place: "FILE:LINE:COL: KEY" in a file, "--set KEY" for an override.
using Where = std::function<std::string(const toml::source_region&, std::string_view key)>;

// The parser's fail: throws InputError("WHERE: WHAT"), WHERE from the parser's Where.
class Fail {
 public:
  explicit Fail(Where where) : where_(std::move(where)) {}
  [[noreturn]] void operator()(const toml::source_region& at, std::string_view key, const std::string& what) const;
  [[noreturn]] void operator()(const toml::node& n, std::string_view key, const std::string& what) const {
    (*this)(n.source(), key, what);
  }
  const Where& where() const { return where_; }

 private:
  Where where_;
};

// A number as messages print it (%.10g).
std::string number_text(double v);
// The shortest TOML text that reads back as v, a float staying a float ("0.95", "2.0", "1e-06").
std::string toml_text(double v);
// "got ..." for a wrong-type message: the type, and the value for short scalars
// ("got a string \"x\"", "got an integer 3", "got a table").
std::string got(const toml::node& n);
// "\"word\"": a word as TOML text (and as messages quote it).
std::string quoted(std::string_view word);
// "\"a\", \"b\", \"c\"" for "expected one of ..." messages.
std::string quoted_list(std::span<const std::string_view> words);

// The entries of `t` in the order the file wrote them (toml++ iterates keys alphabetically): the
// first problem in a file is the one reported.
std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t);

// A finite number (integer or float).
double number(const Fail& fail, const toml::node& n, std::string_view key);
// An integer >= min_value.
std::int64_t integer(const Fail& fail, const toml::node& n, std::string_view key, std::int64_t min_value);
std::string string(const Fail& fail, const toml::node& n, std::string_view key);
// The index of the string among `words` ("expected one of \"a\", \"b\", got \"c\"" otherwise).
std::size_t choice(const Fail& fail, const toml::node& n, std::string_view key, std::span<const std::string_view> words);
// The enum E whose word the string is: E's values are 0..N-1 in the order of `words` (every
// word list of core/design.hpp, io/job.hpp and io/study_spec.hpp is spelled so).
template <class E>
E word(const Fail& fail, const toml::node& n, std::string_view key, std::span<const std::string_view> words) {
  return static_cast<E>(choice(fail, n, key, words));
}
// A table / an array; otherwise "expected WHAT, got ...".
const toml::table& table(const Fail& fail, const toml::node& n, std::string_view key, std::string_view what);
const toml::array& array(const Fail& fail, const toml::node& n, std::string_view key, std::string_view what);
// Refuses a field of the inline table `t` not among `allowed`, at that field's key:
// "unknown field 'f' (expected a, b, c)".
void fields(const Fail& fail, const toml::table& t, std::string_view key, std::initializer_list<std::string_view> allowed);

// Whether a parameter takes whole numbers only (core/parameters.hpp: Sign, PositiveInteger).
bool integer_rule(ValueRule r);
// A value of the numeric parameter `spec`, checked against its rule: an integer for whole-number
// rules, a finite number otherwise; then core/parameters.hpp's check_value.
double parameter_value(const Fail& fail, const ParameterSpec& spec, const toml::node& n, std::string_view key);

}  // namespace pw::toml_read
