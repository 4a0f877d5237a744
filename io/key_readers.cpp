// pipewalker/io/key_readers.cpp — one TOML value into one job key's field; see io/key_readers.hpp.
#include "io/key_readers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>

#include "core/parameters.hpp"
#include "io/job.hpp"
#include "io/points_csv.hpp"
#include "io/study_key_readers.hpp"
#include "job/keys.hpp"

namespace pw::key_read {

using namespace toml_read;

namespace {

// ---- keys and their names in messages --------------------------------------------------------

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

bool is_known_key(std::string_view key) {
  const auto& k = known_job_keys();
  return std::find(k.begin(), k.end(), key) != k.end();
}

// Every table holding known keys: "robot", "drives", "drives.hip", ...
const std::vector<std::string>& known_tables() {
  static const std::vector<std::string> tables = [] {
    std::vector<std::string> t;
    for (const auto& k : known_job_keys())
      for (auto dot = k.find('.'); dot != std::string::npos; dot = k.find('.', dot + 1))
        if (std::find(t.begin(), t.end(), k.substr(0, dot)) == t.end()) t.push_back(k.substr(0, dot));
    return t;
  }();
  return tables;
}

bool is_known_table(std::string_view prefix) {
  const auto& t = known_tables();
  return std::find(t.begin(), t.end(), prefix) != t.end();
}

std::string closest(std::string_view key, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const auto& k : candidates) {
    if (k == key) continue;  // the user typed it: suggesting it back helps nobody
    std::size_t d = edit_distance(key, k);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

const ParameterSpec& parameter(const Context& c, const toml::node& n, std::string_view key, const std::string& name) {
  const ParameterSpec* spec = find_parameter(name);
  if (!spec) c.fail(n, key, "unknown parameter '" + name + "'" + nearest_parameter(name));
  return *spec;
}

[[noreturn]] void fail_integer(const Context& c, const toml::node& n, const std::string& what) {
  if (auto i = n.value_exact<std::int64_t>()) c.fail(n, c.key, "expected " + what + ", got " + std::to_string(*i));
  c.fail(n, c.key, "expected " + what + ", " + got(n));
}

std::int64_t any_integer(const Context& c, const toml::node& n, const std::string& what) {
  auto i = n.value_exact<std::int64_t>();
  if (!i) fail_integer(c, n, what);
  return *i;
}

// ---- [sweep] axes ----------------------------------------------------------------------------

// n = floor((to - from)/step + 1e-9) + 1 points from + k step; `to` inclusive, and a last point
// within rounding of `to` is set to `to` exactly. Each point is the decimal number a user
// would write: from + k step rounded to the decimals of from and step (0.13 + 8 x 0.01 is
// 0.21, not 0.21000000000000002), so files select by value exactly (range_decimals).
std::vector<double> resolve_range(double from, double to, double step) {
  double span = (to - from) / step + 1e-9;
  if (span > 2e7) return std::vector<double>(10'000'001);
  auto n = static_cast<std::size_t>(std::floor(span)) + 1;
  std::vector<double> v(n);
  const int d = std::max(range_decimals(from), range_decimals(step));
  const double scale = std::pow(10.0, d);
  for (std::size_t k = 0; k < n; ++k) {
    const double x = from + static_cast<double>(k) * step;
    const double r = std::round(x * scale) / scale;  // nearest double to the decimal m / 10^d
    v[k] = d >= 0 && std::abs(x * scale) < 1e15 ? r : x;
  }
  if (std::abs(v.back() - to) <= 1e-9 * std::abs(step)) v.back() = to;
  return v;
}

// The first value of `values` (in order) equal to an earlier one: (its index, the earlier's), or
// none. O(n log n): long explicit axes are checked in a blink.
std::optional<std::pair<std::size_t, std::size_t>> first_repeat(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::optional<std::pair<std::size_t, std::size_t>> first;
  for (std::size_t i = 1; i < order.size(); ++i) {
    if (values[order[i]] != values[order[i - 1]]) continue;
    // order[i - 1] is the earliest of its run while runs are scanned from their start.
    std::size_t j = i;
    while (j > 0 && values[order[j - 1]] == values[order[i]]) --j;
    const std::pair<std::size_t, std::size_t> rep{order[i], order[j]};
    if (!first || rep.first < first->first) first = rep;
  }
  return first;
}

// { key, lower, upper } over a numeric parameter that takes any number between its bounds.
template <class B>
B bounded(const Context& c, const toml::table& t, const std::string& label, const toml::node& at) {
  fields(c.fail, t, label, {"key", "lower", "upper"});
  for (auto f : {"key", "lower", "upper"})
    if (!t.contains(f)) c.fail(at, label, std::string("missing field '") + f + "' (expected { key = ..., lower = ..., upper = ... })");
  B b;
  b.key = string(c.fail, *t.get("key"), label + ".key");
  const std::string named = label + " (" + b.key + ")";
  const ParameterSpec* spec = find_parameter(b.key);
  if (!spec) c.fail(*t.get("key"), named + ".key", not_numeric_parameter(b.key));
  if (integer_rule(spec->rule))
    c.fail(*t.get("key"), named + ".key", "'" + b.key + "' takes whole numbers: it cannot be sampled between bounds");
  b.lower = parameter_value(c.fail, *spec, *t.get("lower"), named + ".lower");
  b.upper = parameter_value(c.fail, *spec, *t.get("upper"), named + ".upper");
  if (!(b.lower < b.upper))
    c.fail(at, named, "expected lower < upper, got lower = " + number_text(b.lower) + ", upper = " + number_text(b.upper));
  return b;
}

template <class B>
void bounded_list(const Context& c, const toml::node& n, std::vector<B>& out, std::string_view what) {
  const auto& arr = array(c.fail, n, c.key, "an array of { key = ..., lower = ..., upper = ... }");
  out.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string vk = c.key + "[" + std::to_string(i) + "]";
    const toml::table& t = table(c.fail, arr[i], vk, "{ key = ..., lower = ..., upper = ... }");
    B b;
    if constexpr (std::is_same_v<B, BoundedParameter>) b = sampled_parameter(c, t, vk, arr[i]);  // with a distribution
    else b = bounded<B>(c, t, vk, arr[i]);
    for (const auto& other : out)
      if (keys_overlap(other.key, b.key)) c.fail(arr[i], vk, "'" + b.key + "' overlaps " + std::string(what) + " '" + other.key + "'");
    out.push_back(std::move(b));
  }
}

SweepAxis grid_axis(const Context& c, const toml::table& t, std::string ak, const toml::node& at,
                    const std::vector<SweepAxis>& earlier) {
  fields(c.fail, t, ak, {"key", "values", "from", "to", "step", "lower", "upper"});
  if (!t.contains("key")) c.fail(at, ak, "missing field 'key'");
  SweepAxis axis;
  axis.key = string(c.fail, *t.get("key"), ak + ".key");
  ak += " (" + axis.key + ")";  // name the parameter in every message about this axis
  const ParameterSpec* spec = find_parameter(axis.key);
  if (!spec) c.fail(*t.get("key"), ak + ".key", not_numeric_parameter(axis.key));
  for (const auto& other : earlier)
    if (keys_overlap(other.key, axis.key))
      c.fail(*t.get("key"), ak + ".key", "'" + axis.key + "' overlaps axis '" + other.key + "' (each parameter at most once)");

  const bool has_values = t.contains("values");
  const bool has_range = t.contains("from") || t.contains("to") || t.contains("step");
  if (has_values == has_range)
    c.fail(at, ak, has_values ? "give either 'values' or 'from', 'to', 'step', not both"
                              : "expected 'values = [...]' or 'from', 'to' and 'step'");
  if (has_values) {
    const auto& vals = array(c.fail, *t.get("values"), ak + ".values", "an array of numbers");
    if (vals.empty()) c.fail(*t.get("values"), ak + ".values", "expected at least one value");
    if (vals.size() > kMaxSampledPoints)
      c.fail(*t.get("values"), ak + ".values", "more than 10^8 values");
    axis.values.reserve(vals.size());
    for (std::size_t j = 0; j < vals.size(); ++j) axis.values.push_back(parameter_value(c.fail, *spec, vals[j], axis.key));
    if (const auto rep = first_repeat(axis.values))
      c.fail(vals[rep->first], ak + ".values[" + std::to_string(rep->first) + "]",
             "value " + number_text(axis.values[rep->first]) + " appears twice (also values[" + std::to_string(rep->second) + "])");
    return axis;
  }
  for (auto f : {"from", "to", "step"})
    if (!t.contains(f)) c.fail(at, ak, std::string("missing field '") + f + "' of the range");
  const double from = number(c.fail, *t.get("from"), ak + ".from");
  const double to = number(c.fail, *t.get("to"), ak + ".to");
  const double step = number(c.fail, *t.get("step"), ak + ".step");
  const toml::node& sn = *t.get("step");
  if (step == 0) c.fail(sn, ak + ".step", "must not be 0");
  if ((to - from) * step < 0)
    c.fail(sn, ak + ".step", "step " + number_text(step) + " has the wrong sign for from = " + number_text(from) +
                                 " to = " + number_text(to) + " (empty range)");
  axis.values = resolve_range(from, to, step);
  if (axis.values.size() > 10'000'000) c.fail(sn, ak + ".step", "range has more than 10^7 points");
  for (double v : axis.values)
    if (auto why = check_value(*spec, v)) c.fail(at, axis.key, *why + ", got " + number_text(v) + " in the range");
  return axis;
}

// points = [ { robot.l2 = 0.2, gait.s = 0.1 }, ... ]: a design's keys, nested tables flattened.
void flatten(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : in_file_order(t)) {
    std::string key = prefix.empty() ? std::string(k->str()) : prefix + "." + std::string(k->str());
    if (v->is_table() && !find_parameter(key)) flatten(*v->as_table(), key, out);
    else out.emplace_back(key, v);
  }
}

}  // namespace

std::string nearest_parameter(std::string_view key) {
  std::vector<std::string> keys;
  for (const auto& p : parameter_table()) keys.emplace_back(p.key);
  const std::string near = closest(key, keys);
  return near.empty() ? std::string() : " (did you mean '" + near + "'?)";
}

std::string unknown_key_hint(std::string_view key, bool table) {
  std::string hint = "(";
  std::string near = closest(key, table ? known_tables() : known_job_keys());
  if (!near.empty()) hint += "did you mean '" + near + "'? ";
  std::string group(key.substr(0, key.find('.')));
  std::vector<std::string> list;
  if (key.find('.') != std::string_view::npos && is_known_table(group)) {
    for (const auto& k : known_job_keys())
      if (k.compare(0, group.size() + 1, group + ".") == 0) list.push_back(k);
  } else {
    for (const auto& k : known_job_keys()) {
      std::string g = k.substr(0, k.find('.'));
      if (std::find(list.begin(), list.end(), g) == list.end()) list.push_back(g);
    }
  }
  hint += "expected one of ";
  for (std::size_t i = 0; i < list.size(); ++i) hint += (i ? ", " : "") + list[i];
  return hint + ")";
}

std::string not_numeric_parameter(std::string_view key) {
  if (is_known_key(base_key(key)))
    return "'" + std::string(key) + "' is a job key but not a numeric parameter (only number-valued keys such as "
           "robot.l2 or gait.x2[1] can vary; set '" + std::string(key) + "' in the job or with --set instead)";
  return "unknown parameter '" + std::string(key) + "' " + unknown_key_hint(base_key(key));
}

// ---- scalars ---------------------------------------------------------------------------------

void read(const Context& c, const toml::node& n, std::string& field, rule::Text) { field = string(c.fail, n, c.key); }
void read(const Context& c, const toml::node& n, std::string& field, rule::NonEmptyText) {
  field = string(c.fail, n, c.key);
  if (field.empty()) c.fail(n, c.key, "expected a non-empty string");
}

std::int64_t integer(const Context& c, const toml::node& n, const rule::Integer& r) {
  const std::int64_t i = any_integer(c, n, rule::describe(r));
  if (i < r.lo || i > r.hi) fail_integer(c, n, rule::describe(r));
  return i;
}
std::int64_t integer(const Context& c, const toml::node& n, const rule::EvenInteger& r) {
  const std::int64_t i = any_integer(c, n, rule::describe(r));
  if (i < r.lo || i > r.hi || i % 2) fail_integer(c, n, rule::describe(r));
  return i;
}
std::int64_t integer(const Context& c, const toml::node& n, const rule::ZeroOrInteger& r) {
  const std::int64_t i = any_integer(c, n, rule::describe(r));
  if (i != 0 && (i < r.lo || i > r.hi)) fail_integer(c, n, rule::describe(r));
  return i;
}

void read(const Context& c, const toml::node& n, double& field, const rule::Real& r) {
  const double x = number(c.fail, n, c.key);
  const bool low = r.lo_open ? !(x > r.lo) : !(x >= r.lo);
  const bool high = r.hi_open ? !(x < r.hi) : !(x <= r.hi);
  if (low || high) c.fail(n, c.key, "expected " + rule::describe(r) + ", got " + number_text(x));
  field = x;
}

// gait.lift: a number [m] (Delta fixed), "min" (0.5 min(h-l1, h-l2), docs/MODEL.md#swing-height)
// or "max" (0.5 max(h-l1, h-l2), as printed in (3.11)'s text).
void read(const Context& c, const toml::node& n, Design& d, rule::Lift) {
  if (n.is_string()) {
    d.lift_rule = word<LiftRule>(c.fail, n, c.key, words<LiftRule>().first(2));  // "fixed" is a number
    return;
  }
  if (!n.is_number()) c.fail(n, c.key, "expected a number [m] or \"min\" or \"max\", " + got(n));
  const ParameterSpec* spec = find_parameter("gait.lift");  // the table's row sets Fixed
  spec->set(d, parameter_value(c.fail, *spec, n, c.key));
}

// ---- [sweep] ---------------------------------------------------------------------------------

void read(const Context& c, const toml::node& n, SweepSpec& sweep, rule::SweepAxes) {
  const auto& arr = array(c.fail, n, c.key, "an array of axes { key = ..., values = [...] } or { key = ..., from, to, step }");
  sweep.axes.clear();
  sweep.bounded.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string ak = c.key + "[" + std::to_string(i) + "]";
    if (!arr[i].is_table())
      c.fail(arr[i], ak, "expected { key = ..., values = [...] } or { key = ..., from, to, step }, " + got(arr[i]));
    const auto& t = *arr[i].as_table();
    if (is_sampled_parameter(t)) {  // a sampled axis, with its distribution
      BoundedParameter b = sampled_parameter(c, t, ak, arr[i]);
      for (const auto& other : sweep.bounded)
        if (keys_overlap(other.key, b.key))
          c.fail(arr[i], ak, "'" + b.key + "' overlaps axis '" + other.key + "' (each parameter at most once)");
      if (sweep.bounded.empty()) sweep.bounded_where = c.where(arr[i].source(), ak);
      sweep.bounded.push_back(std::move(b));
      continue;
    }
    sweep.axes.push_back(grid_axis(c, t, ak, arr[i], sweep.axes));
  }
}

void read(const Context& c, const toml::node& n, SweepSpec& sweep, rule::Sampling) {
  const std::string& key = c.key;
  const auto& t = table(c.fail, n, key, "{ method = \"sobol\" | \"lhs\" | \"random\", n = ..., seed = ... }");
  fields(c.fail, t, key, {"method", "n", "seed", "scramble"});
  SamplingSpec s;
  if (!t.contains("method"))
    c.fail(n, key, "missing field 'method' (expected one of " + quoted_list(words<SamplingMethod>()) + ")");
  if (!t.contains("n")) c.fail(n, key, "missing field 'n' (the number of points, >= 2)");
  s.method = word<SamplingMethod>(c.fail, *t.get("method"), key + ".method", words<SamplingMethod>());
  const Context cn{c.fail, key + ".n", c.job_dir};
  s.n = static_cast<std::uint64_t>(integer(cn, *t.get("n"), rule::Integer{2, std::int64_t(kMaxSampledPoints)}));
  if (t.contains("seed")) s.seed = std::uint64_t(integer(c.fail, *t.get("seed"), key + ".seed", 0));
  if (t.contains("scramble")) {
    if (s.method != SamplingMethod::Sobol) c.fail(*t.get("scramble"), key + ".scramble", "only method = \"sobol\" is scrambled");
    s.scramble = word<SobolScramble>(c.fail, *t.get("scramble"), key + ".scramble", words<SobolScramble>());
  }
  sweep.sampling = s;
  sweep.sampling_where = c.where(n.source(), key);
}

// points = "designs.csv" | [ { robot.l2 = 0.2, gait.s = 0.1 }, ... ]
void read(const Context& c, const toml::node& n, SweepSpec& sweep, rule::Points) {
  const std::string& key = c.key;
  sweep.points_where = c.where(n.source(), key);
  if (n.is_string()) {
    const std::string file = string(c.fail, n, key);
    if (file.empty()) c.fail(n, key, "expected a CSV file name");
    std::filesystem::path path(file);
    if (path.is_relative() && !c.job_dir.empty()) path = std::filesystem::path(c.job_dir) / path;
    PointList pl = read_points_csv(path.string());
    pl.source = file;
    pl.resolved_path = path.string();
    sweep.points = std::move(pl);
    return;
  }
  const auto& arr = array(c.fail, n, key, "a CSV file name, or an inline list [ { robot.l2 = ..., gait.s = ... }, ... ]");
  if (arr.empty()) c.fail(n, key, "expected at least one design");
  if (arr.size() > kMaxSampledPoints) c.fail(n, key, "more than 10^8 designs");
  PointList pl;
  pl.source = "inline";
  std::vector<const ParameterSpec*> specs;
  std::vector<std::pair<std::string, const toml::node*>> kv;
  for (std::size_t r = 0; r < arr.size(); ++r) {
    const std::string rk = key + "[" + std::to_string(r) + "]";
    const auto& t = table(c.fail, arr[r], rk, "a design { KEY = VALUE, ... }");
    kv.clear();
    flatten(t, "", kv);
    if (r == 0) {
      for (const auto& [k, v] : kv) {
        specs.push_back(&parameter(c, *v, rk + "." + k, k));
        for (const auto& other : pl.keys)
          if (keys_overlap(other, k)) c.fail(*v, rk + "." + k, "'" + k + "' overlaps '" + other + "'");
        pl.keys.push_back(k);
      }
      if (pl.keys.empty()) c.fail(arr[r], rk, "expected at least one KEY = VALUE");
      pl.values.reserve(arr.size() * pl.keys.size());
    }
    if (kv.size() != pl.keys.size())
      c.fail(arr[r], rk, "expected the same keys as the first design (" + std::to_string(pl.keys.size()) + ")");
    for (std::size_t col = 0; col < pl.keys.size(); ++col) {
      // Usually in the first design's order: look there first.
      auto it = col < kv.size() && kv[col].first == pl.keys[col]
                    ? kv.begin() + std::ptrdiff_t(col)
                    : std::find_if(kv.begin(), kv.end(), [&](const auto& e) { return e.first == pl.keys[col]; });
      if (it == kv.end()) c.fail(arr[r], rk, "missing '" + pl.keys[col] + "' (every design names the first design's keys)");
      pl.values.push_back(parameter_value(c.fail, *specs[col], *it->second, rk + "." + pl.keys[col]));
    }
  }
  sweep.points = std::move(pl);
}

void read(const Context& c, const toml::node& n, SweepSpec& sweep, rule::Zip) {
  const std::string& key = c.key;
  const auto& arr = array(c.fail, n, key, "an array of axes { key = ..., values = [...] } that vary together");
  if (arr.size() < 2) c.fail(n, key, "expected at least two axes that vary together");
  sweep.zip.clear();
  sweep.zip_where = c.where(n.source(), key);
  for (std::size_t i = 0; i < arr.size(); ++i) {
    std::string ak = key + "[" + std::to_string(i) + "]";
    const auto& t = table(c.fail, arr[i], ak, "{ key = ..., values = [...] }");
    fields(c.fail, t, ak, {"key", "values"});
    if (!t.contains("key") || !t.contains("values")) c.fail(arr[i], ak, "expected { key = ..., values = [...] }");
    SweepAxis axis;
    axis.key = string(c.fail, *t.get("key"), ak + ".key");
    ak += " (" + axis.key + ")";
    const ParameterSpec& spec = parameter(c, *t.get("key"), ak + ".key", axis.key);
    for (const auto& other : sweep.zip)
      if (keys_overlap(other.key, axis.key))
        c.fail(*t.get("key"), ak + ".key", "'" + axis.key + "' overlaps zipped axis '" + other.key + "'");
    const auto& vals = array(c.fail, *t.get("values"), ak + ".values", "an array of numbers");
    if (vals.empty()) c.fail(*t.get("values"), ak + ".values", "expected at least one value");
    if (vals.size() > kMaxSampledPoints) c.fail(*t.get("values"), ak + ".values", "more than 10^8 values");
    axis.values.reserve(vals.size());
    for (std::size_t j = 0; j < vals.size(); ++j) axis.values.push_back(parameter_value(c.fail, spec, vals[j], ak + ".values"));
    if (!sweep.zip.empty() && axis.values.size() != sweep.zip[0].values.size())
      c.fail(*t.get("values"), ak + ".values",
             "zipped axes vary together: expected " + std::to_string(sweep.zip[0].values.size()) + " values (as " +
                 sweep.zip[0].key + "), got " + std::to_string(axis.values.size()));
    sweep.zip.push_back(std::move(axis));
  }
}

// ---- [optimize], [sensitivity] ----------------------------------------------------------------

void read(const Context& c, const toml::node& n, std::vector<OptimizeVariable>& field, rule::BoundedKeys) {
  bounded_list(c, n, field, "variable");
}
void read(const Context& c, const toml::node& n, std::vector<BoundedParameter>& field, rule::BoundedKeys) {
  bounded_list(c, n, field, "parameter");
}

void read(const Context& c, const toml::node& n, OptimizeSpec& opt, rule::Starts) {
  opt.starts_where = c.where(n.source(), c.key);
  const auto& arr = array(c.fail, n, c.key, "an array of points (arrays of numbers, one per variable)");
  opt.starts.clear();
  for (std::size_t s = 0; s < arr.size(); ++s) {
    const std::string sk = c.key + "[" + std::to_string(s) + "]";
    const auto& p = array(c.fail, arr[s], sk, "an array of numbers (one per variable)");
    std::vector<double> point;
    for (std::size_t i = 0; i < p.size(); ++i) point.push_back(number(c.fail, p[i], sk + "[" + std::to_string(i) + "]"));
    opt.starts.push_back(std::move(point));
  }
}

}  // namespace pw::key_read
