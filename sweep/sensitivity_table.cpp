// pipewalker/sweep/sensitivity_table.cpp — see sweep/sensitivity_table.hpp.
#include "sweep/sensitivity_table.hpp"

#include <cmath>

#include "core/parameters.hpp"
#include "job/study_output.hpp"
#include "job/study_rules.hpp"

namespace pw {

SensitivityTable to_table(const SensitivitySpec& spec, const SensitivityResult& r) {
  SensitivityTable t;
  t.method = std::string(word(r.method));
  t.output = r.output;
  t.notes = r.notes;
  t.scramble = r.method == SensitivityMethod::Sobol ? std::string(word(spec.scramble)) : "none";
  for (const auto& p : r.parameters) {
    t.keys.push_back(p.key);
    t.lower.push_back(p.lower);
    t.upper.push_back(p.upper);
    const ParameterSpec* ps = find_parameter(p.key);
    t.units.push_back(ps ? std::string(ps->unit) : "1");
    t.distributions.push_back("{ " + distribution_fields(p) + " }");
  }
  const std::string out_units(study_output_units(r.output));
  t.output_units = out_units;
  if (r.method == SensitivityMethod::Sobol) {
    const std::vector<double>* v[] = {&r.sobol.S1, &r.sobol.S1_conf, &r.sobol.ST, &r.sobol.ST_conf};
    std::size_t k = 0;
#define PW_COLUMN(NAME, DESCRIPTION) t.columns.push_back({#NAME, "1", DESCRIPTION, *v[k++]});
    PW_SOBOL_COLUMNS(PW_COLUMN)
#undef PW_COLUMN
    t.used = r.sobol.used;
    t.output_mean = r.sobol.mean;
    t.output_variance = r.sobol.variance;
  } else {
    const std::vector<double>* v[] = {&r.morris.mu, &r.morris.mu_star, &r.morris.mu_star_conf, &r.morris.sigma};
    std::size_t k = 0;
#define PW_COLUMN(NAME, DESCRIPTION) t.columns.push_back({#NAME, out_units, DESCRIPTION, *v[k++]});
    PW_MORRIS_COLUMNS(PW_COLUMN)
#undef PW_COLUMN
    for (auto e : r.morris.effects) t.used += e;
    t.levels = spec.levels;
  }
  t.n = spec.n;
  t.seed = spec.seed;
  t.bootstrap = spec.bootstrap;
  t.confidence = spec.confidence;
  t.evaluations = r.evaluations;
  t.feasible_fraction = r.feasible_fraction;
  return t;
}

SensitivityResult from_table(const SensitivityTable& t) {
  SensitivityResult r;
  r.method = from_word<SensitivityMethod>(t.method).value_or(SensitivityMethod::Sobol);
  r.output = t.output;
  r.notes = t.notes;
  for (std::size_t i = 0; i < t.keys.size(); ++i) r.parameters.push_back({t.keys[i], t.lower[i], t.upper[i], {}});
  auto col = [&](const char* name) {
    const SensitivityColumn* c = t.column(name);
    return c ? c->values : std::vector<double>(t.keys.size(), std::nan(""));
  };
  if (r.method == SensitivityMethod::Sobol) {
    r.sobol.S1 = col("S1");
    r.sobol.S1_conf = col("S1_conf");
    r.sobol.ST = col("ST");
    r.sobol.ST_conf = col("ST_conf");
    r.sobol.used = t.used;
    r.sobol.mean = t.output_mean;
    r.sobol.variance = t.output_variance;
  } else {
    r.morris.mu = col("mu");
    r.morris.mu_star = col("mu_star");
    r.morris.mu_star_conf = col("mu_star_conf");
    r.morris.sigma = col("sigma");
  }
  r.evaluations = t.evaluations;
  r.feasible_fraction = t.feasible_fraction;
  return r;
}

}  // namespace pw
