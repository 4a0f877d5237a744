// pipewalker/sweep/uncertainty_table.cpp — see sweep/uncertainty_table.hpp.
#include "sweep/uncertainty_table.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameters.hpp"
#include "job/study_output.hpp"
#include "job/study_rules.hpp"

namespace pw {
namespace {
constexpr const char* kStatistics[] = {"P_walk", "mean", "std"};
}

UncertaintyTable to_table(const UncertaintyResult& r) {
  UncertaintyTable t;
  const Propagation& e = r.estimates;
  t.output = r.output;
  t.output_units = std::string(study_output_units(r.output));
  t.output_description = std::string(study_output_text(r.output));
  t.method = std::string(word(r.method));
  t.scramble = r.method == SamplingMethod::Sobol ? std::string(word(r.scramble)) : "none";
  t.n = r.n;
  t.seed = r.seed;
  t.evaluations = e.n;
  t.used = e.used;
  t.walking = e.events;
  t.confidence = r.confidence;
  for (const auto& [name, x] : {std::pair{kStatistics[0], e.event}, std::pair{kStatistics[1], e.mean},
                                std::pair{kStatistics[2], e.sd}}) {
    t.statistic.push_back(name);
    t.statistic_value.push_back(x.value);
    t.statistic_lower.push_back(x.lower);
    t.statistic_upper.push_back(x.upper);
  }
  for (std::size_t i = 0; i < e.levels.size(); ++i) {
    t.quantile.push_back(e.levels[i]);
    t.quantile_value.push_back(e.quantiles[i].value);
    t.quantile_lower.push_back(e.quantiles[i].lower);
    t.quantile_upper.push_back(e.quantiles[i].upper);
  }
  for (std::size_t i = 0; i < e.thresholds.size(); ++i) {
    t.threshold.push_back(e.thresholds[i]);
    t.exceedance.push_back(e.exceedance[i].value);
    t.exceedance_lower.push_back(e.exceedance[i].lower);
    t.exceedance_upper.push_back(e.exceedance[i].upper);
  }
  const std::size_t d = r.parameters.size();
  const double nan = std::nan("");
  for (auto* v : {&t.failing_ks, &t.failing_critical, &t.failing_lower, &t.failing_upper, &t.failing_share,
                  &t.failing_median_unit})
    v->assign(d, nan);
  for (std::size_t j = 0; j < d; ++j) {
    const BoundedParameter& p = r.parameters[j];
    t.keys.push_back(p.key);
    const ParameterSpec* ps = find_parameter(p.key);
    t.units.push_back(ps ? std::string(ps->unit) : "1");
    t.distributions.push_back("{ " + distribution_fields(p) + " }");
  }
  for (const auto& s : r.failing) {  // ranked; stored in parameter order
    t.failing_ks[s.input] = s.ks;
    t.failing_critical[s.input] = s.critical;
    t.failing_lower[s.input] = s.lower;
    t.failing_upper[s.input] = s.upper;
    t.failing_share[s.input] = s.share_all;
    t.failing_median_unit[s.input] = s.median_unit;
  }
  t.notes = r.notes;
  return t;
}

UncertaintyResult from_table(const UncertaintyTable& t) {
  UncertaintyResult r;
  Propagation& e = r.estimates;
  r.output = t.output;
  r.method = from_word<SamplingMethod>(t.method).value_or(SamplingMethod::Sobol);
  r.scramble = from_word<SobolScramble>(t.scramble).value_or(SobolScramble::None);
  r.n = t.n;
  r.seed = t.seed;
  r.confidence = t.confidence;
  e.n = t.evaluations;
  e.used = t.used;
  e.events = t.walking;
  auto stat = [&](const char* name) {
    for (std::size_t i = 0; i < t.statistic.size(); ++i)
      if (t.statistic[i] == name) return Estimate{t.statistic_value[i], t.statistic_lower[i], t.statistic_upper[i]};
    return Estimate{};
  };
  e.event = stat(kStatistics[0]);
  e.mean = stat(kStatistics[1]);
  e.sd = stat(kStatistics[2]);
  e.levels = t.quantile;
  for (std::size_t i = 0; i < t.quantile.size(); ++i)
    e.quantiles.push_back({t.quantile_value[i], t.quantile_lower[i], t.quantile_upper[i]});
  e.thresholds = t.threshold;
  for (std::size_t i = 0; i < t.threshold.size(); ++i)
    e.exceedance.push_back({t.exceedance[i], t.exceedance_lower[i], t.exceedance_upper[i]});
  for (std::size_t j = 0; j < t.keys.size(); ++j) {
    r.parameters.push_back({t.keys[j], 0, 0, {}});
    if (std::isfinite(t.failing_ks[j]))
      r.failing.push_back({j, t.failing_ks[j], t.failing_critical[j], t.failing_lower[j], t.failing_upper[j],
                           t.failing_share[j], t.failing_median_unit[j]});
  }
  std::stable_sort(r.failing.begin(), r.failing.end(), [](const InputShift& a, const InputShift& b) { return a.ks > b.ks; });
  r.notes = t.notes;
  return r;
}

}  // namespace pw
