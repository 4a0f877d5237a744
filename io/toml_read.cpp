// pipewalker/io/toml_read.cpp — typed readers of one TOML value; see io/toml_read.hpp.
#include "io/toml_read.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "io/job.hpp"

namespace pw::toml_read {

void Fail::operator()(const toml::source_region& at, std::string_view key, const std::string& what) const {
  throw InputError(where_(at, key) + ": " + what);
}

std::string number_text(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string toml_text(double v) {
  char buf[40];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // TOML: a float stays a float
  return s;
}

namespace {
std::string_view type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}
}  // namespace

std::string got(const toml::node& n) {
  std::string s = "got ";  // (appended piecewise: GCC 12 warns falsely on " " + std::string)
  s.append(type_name(n));
  if (auto v = n.value_exact<std::string>()) s.append(" \"").append(*v).append("\"");
  else if (auto i = n.value_exact<std::int64_t>()) s.append(" ").append(std::to_string(*i));
  else if (auto d = n.value_exact<double>()) s.append(" ").append(number_text(*d));
  else if (auto b = n.value_exact<bool>()) s.append(*b ? " true" : " false");
  return s;
}

std::string quoted(std::string_view word) {
  std::string q = "\"";  // (appended piecewise: GCC 12 warns falsely on "\"" + std::string)
  q.append(word).append("\"");
  return q;
}

std::string quoted_list(std::span<const std::string_view> words) {
  std::string s;
  for (auto w : words) s += (s.empty() ? "\"" : ", \"") + std::string(w) + "\"";
  return s;
}

std::vector<std::pair<const toml::key*, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (auto&& [k, v] : t) entries.emplace_back(&k, &v);
  std::stable_sort(entries.begin(), entries.end(), [](const auto& x, const auto& y) {
    const auto &a = x.first->source().begin, &b = y.first->source().begin;
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return entries;
}

double number(const Fail& fail, const toml::node& n, std::string_view key) {
  double x = 0;
  if (auto i = n.value_exact<std::int64_t>()) x = static_cast<double>(*i);
  else if (auto d = n.value_exact<double>()) x = *d;
  else fail(n, key, "expected a number, " + got(n));
  if (!std::isfinite(x)) fail(n, key, "expected a finite number, got " + number_text(x));
  return x;
}

std::int64_t integer(const Fail& fail, const toml::node& n, std::string_view key, std::int64_t min_value) {
  auto i = n.value_exact<std::int64_t>();
  if (!i) fail(n, key, "expected an integer >= " + std::to_string(min_value) + ", " + got(n));
  if (*i < min_value) fail(n, key, "expected an integer >= " + std::to_string(min_value) + ", got " + std::to_string(*i));
  return *i;
}

std::string string(const Fail& fail, const toml::node& n, std::string_view key) {
  auto s = n.value_exact<std::string>();
  if (!s) fail(n, key, "expected a string, " + got(n));
  return *s;
}

std::size_t choice(const Fail& fail, const toml::node& n, std::string_view key, std::span<const std::string_view> words) {
  const std::string s = string(fail, n, key);
  for (std::size_t i = 0; i < words.size(); ++i)
    if (s == words[i]) return i;
  fail(n, key, "expected one of " + quoted_list(words) + ", got \"" + s + "\"");
}

const toml::table& table(const Fail& fail, const toml::node& n, std::string_view key, std::string_view what) {
  if (!n.is_table()) fail(n, key, "expected " + std::string(what) + ", " + got(n));
  return *n.as_table();
}

const toml::array& array(const Fail& fail, const toml::node& n, std::string_view key, std::string_view what) {
  if (!n.is_array()) fail(n, key, "expected " + std::string(what) + ", " + got(n));
  return *n.as_array();
}

void fields(const Fail& fail, const toml::table& t, std::string_view key, std::initializer_list<std::string_view> allowed) {
  for (auto&& [k, v] : t)
    if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
      std::string list;
      for (auto f : allowed) list += (list.empty() ? "" : ", ") + std::string(f);
      fail(k.source(), key, "unknown field '" + std::string(k.str()) + "' (expected " + list + ")");
    }
}

bool integer_rule(ValueRule r) { return r == ValueRule::Sign || r == ValueRule::PositiveInteger; }

double parameter_value(const Fail& fail, const ParameterSpec& spec, const toml::node& n, std::string_view key) {
  double x;
  if (integer_rule(spec.rule)) {
    auto i = n.value_exact<std::int64_t>();
    if (!i) fail(n, key, "expected " + std::string(describe_rule(spec.rule)) + " (an integer), " + got(n));
    x = static_cast<double>(*i);
  } else {
    x = number(fail, n, key);
  }
  if (auto why = check_value(spec, x)) fail(n, key, *why + ", got " + number_text(x));
  return x;
}

}  // namespace pw::toml_read
