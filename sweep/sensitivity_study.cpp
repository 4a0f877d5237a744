// pipewalker/sweep/sensitivity_study.cpp — see sweep/sensitivity_study.hpp.
#include "sweep/sensitivity_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "job/job.hpp"
#include "sweep/study_output.hpp"

namespace pw {

std::vector<std::size_t> SensitivityResult::ranking() const {
  const std::vector<double>& key = method == SensitivityMethod::Sobol ? sobol.ST : morris.mu_star;
  std::vector<std::size_t> order(key.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double ka = std::isfinite(key[a]) ? key[a] : -INFINITY, kb = std::isfinite(key[b]) ? key[b] : -INFINITY;
    return ka > kb;
  });
  return order;
}

SensitivityResult analyse_sensitivity(const SensitivitySpec& spec, const PointSet& points, std::vector<double> y,
                                      std::uint64_t walking, double rounding) {
  if (y.size() != points.size()) throw std::invalid_argument("analyse_sensitivity: one output per design expected");
  SensitivityResult r;
  r.method = spec.method;
  r.output = spec.output;
  r.parameters = spec.parameters;
  r.evaluations = points.size();
  r.y = std::move(y);
  r.feasible_fraction = points.size() ? double(walking) / double(points.size()) : 0.0;
  const std::size_t d = spec.parameters.size();
  try {
    if (spec.method == SensitivityMethod::Sobol)
      r.sobol = sobol_indices(r.y, d, spec.bootstrap, spec.seed, spec.confidence);
    else
      r.morris = morris_indices(points.unit, r.y, d, spec.bootstrap, spec.seed, spec.confidence);
  } catch (const std::invalid_argument& e) {
    char frac[32];
    std::snprintf(frac, sizeof frac, "%.3g", 100 * r.feasible_fraction);
    throw InputError("sensitivity of " + spec.output + ": " + e.what() + " (" + frac + " % of the " +
                     std::to_string(points.size()) +
                     " designs walk); widen the parameters' bounds, or choose another [sensitivity] output");
  }
  if (const std::string note = rounding_note(StudyOutput(spec.output), r.y, rounding); !note.empty())
    r.notes.push_back(note + "; the indices say where V_exact crosses a multiple of solver.dv rather than how it varies");
  return r;
}

std::string sensitivity_table(const SensitivityResult& r) {
  std::size_t w = 9;
  for (const auto& p : r.parameters) w = std::max(w, p.key.size());
  const int kw = int(w);
  char buf[256];
  std::string out;
  if (r.method == SensitivityMethod::Sobol) {
    std::snprintf(buf, sizeof buf, "%-*s  %8s  %8s  %8s  %8s\n", kw, "parameter", "S1", "S1 conf", "ST", "ST conf");
    out += buf;
    for (std::size_t i : r.ranking()) {
      std::snprintf(buf, sizeof buf, "%-*s  %8.4f  %8.4f  %8.4f  %8.4f\n", kw, r.parameters[i].key.c_str(), r.sobol.S1[i],
                    r.sobol.S1_conf[i], r.sobol.ST[i], r.sobol.ST_conf[i]);
      out += buf;
    }
  } else {
    std::snprintf(buf, sizeof buf, "%-*s  %10s  %10s  %10s  %10s\n", kw, "parameter", "mu*", "mu* conf", "mu", "sigma");
    out += buf;
    for (std::size_t i : r.ranking()) {
      std::snprintf(buf, sizeof buf, "%-*s  %10.4g  %10.4g  %10.4g  %10.4g\n", kw, r.parameters[i].key.c_str(),
                    r.morris.mu_star[i], r.morris.mu_star_conf[i], r.morris.mu[i], r.morris.sigma[i]);
      out += buf;
    }
  }
  return out;
}

}  // namespace pw
