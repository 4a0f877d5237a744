// pipewalker/job/study_rules.cpp — see job/study_rules.hpp.
#include "job/study_rules.hpp"

#include "job/study_output.hpp"

#include <cmath>

namespace pw {
namespace rule {

std::string describe(OutputName) {
  return "one of " + study_output_list() + ", or an expression of outputs and keys (as [optimize]'s objective)";
}
std::string describe(Levels) { return "an array of numbers in (0, 1), increasing"; }
std::string describe(Increasing) { return "an array of numbers, increasing"; }
std::string describe(SampledKeys) {
  return "an array of { key = K, lower = A, upper = B } (uniform) or { key = K, distribution = D, ... } over numeric "
         "keys: \"normal\" with mean, sd and truncate = k (cut at +-k sd) or lower and/or upper; \"lognormal\" with "
         "median and log_sd (of log X) or mean and sd (of X), cut as a normal; \"triangular\" with lower, mode, upper";
}

}  // namespace rule

namespace {
std::string number_array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + toml_text::number(v[i]);
  return s + "]";
}
}  // namespace

OptText value_text(const std::string& s, rule::OutputName, TextMode) { return toml_text::quoted(s); }

std::string distribution_fields(const BoundedParameter& p) {
  using toml_text::number;
  const Distribution& d = p.distribution;
  if (d.kind == DistributionKind::Uniform) return "lower = " + number(p.lower) + ", upper = " + number(p.upper);
  std::string s = "distribution = " + toml_text::quoted(word(d.kind));
  auto field = [&](const char* name, double v) {
    if (std::isfinite(v)) s += std::string(", ") + name + " = " + number(v);
  };
  if (d.kind == DistributionKind::Triangular) {
    field("lower", p.lower);
    field("mode", d.mode);
    field("upper", p.upper);
    return s;
  }
  field("mean", d.mean);
  field("sd", d.sd);
  field("median", d.median);
  field("log_sd", d.log_sd);
  field("truncate", d.truncate);
  if (d.cut_lower) field("lower", p.lower);
  if (d.cut_upper) field("upper", p.upper);
  return s;
}
OptText value_text(const std::vector<double>& v, rule::Levels, TextMode) { return number_array(v); }
OptText value_text(const std::vector<double>& v, rule::Increasing, TextMode) { return number_array(v); }
OptText value_text(const std::vector<BoundedParameter>& v, rule::SampledKeys, TextMode m) {
  return value_text(v, rule::BoundedKeys{}, m);  // job/key_text.cpp writes each with its distribution
}

}  // namespace pw
