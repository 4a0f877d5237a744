// pipewalker/sweep/uncertainty_study.cpp — see sweep/uncertainty_study.hpp.
#include "sweep/uncertainty_study.hpp"

#include <cmath>
#include <cstdio>

#include "job/input_error.hpp"
#include "job/study_output.hpp"
#include "sweep/study_output.hpp"

namespace pw {
namespace {

std::string g(double v, int digits = 6) {
  if (!std::isfinite(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string percent(double p) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3g %%", 100 * p);
  return buf;
}

}  // namespace

std::vector<InputShift> UncertaintyResult::telling() const {
  std::vector<InputShift> v;
  for (const auto& s : failing)
    if (s.ks > s.critical) v.push_back(s);
  return v;
}

UncertaintyResult analyse_uncertainty(const UncertaintySpec& spec, const PointSet& points, const std::vector<double>& y,
                                      const std::vector<std::uint8_t>& walk, double rounding) {
  if (y.size() != points.size() || walk.size() != points.size())
    throw std::invalid_argument("analyse_uncertainty: one output and walk flag per design expected");
  UncertaintyResult r;
  r.output = spec.output;
  r.parameters = spec.parameters;
  r.method = spec.method;
  r.scramble = spec.scramble;
  r.n = spec.n;
  r.seed = spec.seed;
  r.confidence = spec.confidence;
  r.estimates = propagate(y, walk, spec.quantiles, spec.thresholds, spec.confidence);
  if (r.estimates.used == 0)
    throw InputError("uncertainty of " + spec.output + ": none of the " + std::to_string(points.size()) +
                     " designs has a value (no design walks); choose output = \"V_exact\" (designs that cannot walk "
                     "count 0) or \"feasible\"");
  r.failing = input_shifts(points.unit, points.values, points.rank(), walk, spec.confidence);
  if (const std::string note = rounding_note(StudyOutput(spec.output), y, rounding); !note.empty())
    r.notes.push_back(note + "; the quantiles are multiples of solver.dv");
  return r;
}

std::string uncertainty_report(const UncertaintyResult& r) {
  const Propagation& e = r.estimates;
  const std::string units(study_output_units(r.output));
  const std::string u = units == "1" ? "" : " " + units;
  std::string out;
  char buf[512];
  const int level = int(std::lround(100 * r.confidence));
  std::snprintf(buf, sizeof buf, "Uncertainty of %s over %zu parameters: %llu designs (%s), %d %% intervals\n",
                r.output.c_str(), r.parameters.size(), static_cast<unsigned long long>(e.n),
                std::string(word(r.method)).c_str(), level);
  out += buf;
  auto row = [&](const std::string& name, const Estimate& x, const std::string& unit) {
    std::snprintf(buf, sizeof buf, "  %-24s %-12s [%s, %s]%s\n", name.c_str(), g(x.value).c_str(), g(x.lower).c_str(),
                  g(x.upper).c_str(), unit.c_str());
    out += buf;
  };
  row("P(walks)", e.event, "");
  if (e.used != e.n) {
    std::snprintf(buf, sizeof buf, "  (%s of the walking designs only: %llu)\n", r.output.c_str(),
                  static_cast<unsigned long long>(e.used));
    out += buf;
  }
  row("mean", e.mean, u);
  row("sd", e.sd, u);
  for (std::size_t i = 0; i < e.levels.size(); ++i) row("quantile " + g(e.levels[i]), e.quantiles[i], u);
  for (std::size_t i = 0; i < e.thresholds.size(); ++i)
    row("P(" + r.output + " >= " + g(e.thresholds[i]) + ")", e.exceedance[i], "");
  const std::uint64_t failing = e.n - e.events;
  if (failing > 0 && e.events > 0) {
    const auto tell = r.telling();
    std::snprintf(buf, sizeof buf, "The %llu designs that cannot walk (%s)", static_cast<unsigned long long>(failing),
                  percent(double(failing) / double(e.n)).c_str());
    out += buf;
    if (tell.empty()) {
      out += " differ from the others in no parameter beyond chance (Kolmogorov-Smirnov)\n";
    } else {
      out += " have in common:\n";
      for (const auto& s : tell) {
        const BoundedParameter& p = r.parameters[s.input];
        std::snprintf(buf, sizeof buf,
                      "  %-24s %s: 90 %% of them in [%s, %s], against %s of all designs (KS distance %.2f > %.2f)\n",
                      p.key.c_str(), s.median_unit < 0.4 ? "low" : s.median_unit > 0.6 ? "high" : "mid-range", g(s.lower).c_str(), g(s.upper).c_str(),
                      percent(s.share_all).c_str(), s.ks, s.critical);
        out += buf;
      }
    }
  } else if (e.events == 0) {
    out += "No design walks.\n";
  }
  for (const auto& n : r.notes) out += "note: " + n + "\n";
  return out;
}

}  // namespace pw
