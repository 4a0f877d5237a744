// pipewalker/io/study_key_readers.cpp — see io/study_key_readers.hpp.
#include "io/study_key_readers.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameters.hpp"
#include "core/user_keys.hpp"
#include "expr/expression.hpp"
#include "io/sweep_fields.hpp"
#include "job/study_output.hpp"

namespace pw::key_read {

using namespace toml_read;

namespace {

// How far into its tails an uncut normal (of the log, for a lognormal) is sampled: the quantile
// transform (sweep/quantile_transform.hpp) keeps P in [2^-54, 1 - 2^-53], i.e. within 8.3 sd.
constexpr double kReachSd = 8.3;
// Most entries of a list of levels or thresholds.
constexpr std::size_t kMaxListed = 10'000;

template <class Check>
void increasing_numbers(const Context& c, const toml::node& n, std::vector<double>& field, std::string_view what,
                        Check check) {
  const auto& arr = array(c.fail, n, c.key, what);
  if (arr.size() > kMaxListed) c.fail(n, c.key, "more than 10^4 values");
  field.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string ik = c.key + "[" + std::to_string(i) + "]";
    const double x = number(c.fail, arr[i], ik);
    check(arr[i], ik, x);
    if (!field.empty() && !(x > field.back()))
      c.fail(arr[i], ik, "expected increasing values, got " + number_text(x) + " after " + number_text(field.back()));
    field.push_back(x);
  }
}

}  // namespace

void read(const Context& c, const toml::node& n, std::string& field, rule::OutputName) {
  const std::string s = string(c.fail, n, c.key);
  if (!is_study_output(s)) {  // an expression of outputs and keys (its names are checked with the job's [define])
    if (s.find_first_not_of(" \t") == std::string::npos)
      c.fail(n, c.key, "expected one of " + study_output_list() + " or an expression of outputs and keys, got \"\"");
    const std::string expected = "expected one of " + study_output_list() + " or an expression of outputs and keys";
    std::vector<std::string> names;
    try {
      names = expr::names_in(s);
    } catch (const expr::ExprError& e) {
      c.fail(n, c.key, expected + "; \"" + s + "\": syntax error: " + e.what());
    }
    const auto& outputs = design_output_names();
    for (const auto& name : names)  // define.* keys are checked once [define] is read
      if (std::find(outputs.begin(), outputs.end(), name) == outputs.end() && !find_parameter(name) &&
          !is_user_key(name))
        c.fail(n, c.key, expected + "; \"" + s + "\": unknown name '" + name + "' (an output: " +
                             [&] {
                               std::string l;
                               for (const auto& o : outputs) l += (l.empty() ? "" : ", ") + o;
                               return l;
                             }() +
                             "; or a numeric key)");
  }
  field = s;
}

void read(const Context& c, const toml::node& n, std::vector<double>& field, rule::Levels) {
  increasing_numbers(c, n, field, "an array of probability levels in (0, 1)",
                     [&](const toml::node& at, const std::string& k, double x) {
                       if (!(x > 0 && x < 1)) c.fail(at, k, "expected a level in (0, 1), got " + number_text(x));
                     });
}

void read(const Context& c, const toml::node& n, std::vector<double>& field, rule::Increasing) {
  increasing_numbers(c, n, field, "an array of numbers", [](const toml::node&, const std::string&, double) {});
}

void read(const Context& c, const toml::node& n, std::vector<BoundedParameter>& field, rule::SampledKeys) {
  read(c, n, field, rule::BoundedKeys{});  // io/key_readers.cpp: each through sampled_parameter
}

bool is_sampled_parameter(const toml::table& t) {
  return t.contains("lower") || t.contains("upper") || t.contains("distribution");
}

BoundedParameter sampled_parameter(const Context& c, const toml::table& t, const std::string& label, const toml::node& at) {
  fields(c.fail, t, label, {"key", "distribution", "lower", "upper", "mean", "sd", "median", "log_sd", "mode", "truncate"});
  if (!t.contains("key")) c.fail(at, label, "missing field 'key' (expected { key = ..., lower = ..., upper = ... })");
  BoundedParameter b;
  b.key = string(c.fail, *t.get("key"), label + ".key");
  const std::string named = label + " (" + b.key + ")";
  const ParameterSpec* spec = find_parameter(b.key);
  if (!spec) c.fail(*t.get("key"), named + ".key", not_numeric_parameter(b.key));
  if (integer_rule(spec->rule))
    c.fail(*t.get("key"), named + ".key", "'" + b.key + "' takes whole numbers: it cannot be sampled between bounds");
  Distribution& d = b.distribution;
  if (t.contains("distribution"))
    d.kind = word<DistributionKind>(c.fail, *t.get("distribution"), named + ".distribution", words<DistributionKind>());
  const std::string kind(word(d.kind));

  auto has = [&](const char* f) { return t.contains(f); };
  auto node = [&](const char* f) -> const toml::node& { return *t.get(f); };
  auto value = [&](const char* f) { return number(c.fail, node(f), named + "." + f); };
  auto positive = [&](const char* f) {
    const double v = value(f);
    if (!(v > 0)) c.fail(node(f), named + "." + f, std::string("expected ") + f + " > 0, got " + number_text(v));
    return v;
  };
  auto allowed = [&](const char* f) { return parameter_value(c.fail, *spec, node(f), named + "." + f); };
  auto require = [&](std::initializer_list<const char*> need, const std::string& takes) {
    for (const char* f : need)
      if (!has(f)) c.fail(at, named, "missing field '" + std::string(f) + "' (a " + kind + " distribution takes " + takes + ")");
  };
  // The fields of another distribution are refused at their place, first in the file first.
  auto only = [&](std::initializer_list<std::string_view> ok, const std::string& takes) {
    for (const auto& [k, v] : in_file_order(t)) {
      const std::string_view f = k->str();
      if (f == "key" || f == "distribution" || std::find(ok.begin(), ok.end(), f) != ok.end()) continue;
      c.fail(k->source(), named + "." + std::string(f),
             "not a field of a " + kind + " distribution (it takes " + takes + ")");
    }
  };
  auto ordered = [&] {
    if (!(b.lower < b.upper))
      c.fail(at, named, "expected lower < upper, got lower = " + number_text(b.lower) + ", upper = " + number_text(b.upper));
  };

  switch (d.kind) {
    case DistributionKind::Uniform: {
      only({"lower", "upper"}, "lower and upper");
      require({"lower", "upper"}, "lower and upper");
      b.lower = allowed("lower");
      b.upper = allowed("upper");
      ordered();
      return b;
    }
    case DistributionKind::Triangular: {
      const std::string takes = "lower, mode and upper";
      only({"lower", "mode", "upper"}, takes);
      require({"lower", "mode", "upper"}, takes);
      b.lower = allowed("lower");
      b.upper = allowed("upper");
      ordered();
      d.mode = value("mode");
      if (!(d.mode >= b.lower && d.mode <= b.upper))
        c.fail(node("mode"), named + ".mode",
               "expected lower <= mode <= upper, got mode = " + number_text(d.mode) + " outside [" + number_text(b.lower) +
                   ", " + number_text(b.upper) + "]");
      return b;
    }
    case DistributionKind::Normal: {
      const std::string takes = "mean and sd, and truncate = k or lower and/or upper to cut it";
      only({"mean", "sd", "truncate", "lower", "upper"}, takes);
      require({"mean", "sd"}, takes);
      d.mean = value("mean");
      d.sd = positive("sd");
      break;
    }
    case DistributionKind::Lognormal: {
      const std::string takes = "median and log_sd, or mean and sd (of the value), and truncate = k or lower and/or upper to cut it";
      only({"median", "log_sd", "mean", "sd", "truncate", "lower", "upper"}, takes);
      const bool by_median = has("median") || has("log_sd"), by_mean = has("mean") || has("sd");
      if (by_median && by_mean)
        c.fail(node(has("mean") ? "mean" : "sd"), named, "give median and log_sd, or mean and sd, not both");
      if (by_median) {
        require({"median", "log_sd"}, takes);
        d.median = positive("median");
        d.log_sd = positive("log_sd");
      } else {
        require({"mean", "sd"}, takes);
        d.mean = positive("mean");
        d.sd = positive("sd");
      }
      break;
    }
  }

  // A normal or lognormal: where it is cut, that the cut holds probability, and that every value
  // it reaches is one the key allows.
  if (has("truncate")) {
    if (has("lower") || has("upper")) c.fail(node("truncate"), named + ".truncate", "give truncate or lower/upper, not both");
    d.truncate = positive("truncate");
  }
  d.cut_lower = has("lower");
  d.cut_upper = has("upper");
  b.lower = d.cut_lower ? allowed("lower") : natural_lower(d);
  b.upper = d.cut_upper ? allowed("upper") : natural_upper(d);
  ordered();
  const bool log = d.kind == DistributionKind::Lognormal;
  const double mu = log ? d.log_mu() : d.mean, sigma = log ? d.log_sigma() : d.sd;
  auto z_of = [&](double x) { return ((log ? (x > 0 ? std::log(x) : -INFINITY) : x) - mu) / sigma; };
  auto x_of = [&](double z) { return log ? std::exp(mu + z * sigma) : mu + z * sigma; };
  const std::string centre = log ? "the median" : "the mean";
  if (z_of(b.upper) <= -kReachSd || z_of(b.lower) >= kReachSd)
    c.fail(at, named, "the cut [" + number_text(b.lower) + ", " + number_text(b.upper) + "] lies more than 8.3 sd" +
                          (log ? " of the log" : "") + " from " + centre + ": it holds no probability to sample from");
  const double reach_lo = std::max(b.lower, x_of(-kReachSd)), reach_hi = std::min(b.upper, x_of(kReachSd));
  for (const double x : {reach_lo, reach_hi}) {
    const auto why = check_value(*spec, x);
    if (!why) continue;
    const bool low = x == reach_lo;
    const char* field = low ? (d.cut_lower ? "lower" : nullptr) : (d.cut_upper ? "upper" : nullptr);
    if (!field && has("truncate")) field = "truncate";
    const std::string where = low ? "below" : "above";
    const std::string how = (low && !d.cut_lower && !has("truncate")) || (!low && !d.cut_upper && !has("truncate"))
                                ? " (uncut: sampled to 8.3 sd" + std::string(log ? " of the log" : "") + " " + where + " " + centre + ")"
                                : "";
    c.fail(field ? node(field).source() : at.source(), named,
           "this " + kind + " distribution reaches " + number_text(x) + how + ", but '" + b.key + "' " + *why +
               ": cut it inside the key's values (truncate = k, or " + (low ? "lower" : "upper") + " = ...)");
  }
  return b;
}

}  // namespace pw::key_read
