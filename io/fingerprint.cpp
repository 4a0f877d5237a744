// pipewalker/io/fingerprint.cpp — see io/fingerprint.hpp.
#include "io/fingerprint.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "core/parameters.hpp"

namespace pw {
namespace {

// Shortest text that reads back as the same double (std::to_chars without a precision).
std::string shortest(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

bool is_whole_array_row(std::string_view key) {
  return key.find('[') == std::string_view::npos && find_parameter(std::string(key) + "[0]") != nullptr;
}

void line(std::string& out, std::string_view key, const std::string& value) {
  out.append(key).append(" = ").append(value).append("\n");
}

}  // namespace

std::uint64_t fingerprint_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

JobFingerprint resolved_fingerprint(const Job& job, int format_version, std::string_view version) {
  std::string t;
  line(t, "format_version", std::to_string(format_version));
  line(t, "pipewalker_version", quoted(version));
  const Design& d = job.design;
  // Every numeric parameter, element by element; optional ones unset follow others: "default".
  for (const auto& p : parameter_table()) {
    if (is_whole_array_row(p.key)) continue;
    if (p.key == "gait.lift") {
      line(t, p.key, d.lift_rule == LiftRule::Fixed ? shortest(d.lift_value) : quoted(word(d.lift_rule)));
      continue;
    }
    const double v = p.get(d);
    line(t, p.key, std::isnan(v) ? quoted("default") : shortest(v));
  }
  line(t, "solver.kappa", quoted(word(d.solver.kappa)));
  line(t, "solver.mode", quoted(word(d.solver.mode)));
  for (std::size_t i = 0; i < job.sweep.axes.size(); ++i) {
    const auto& a = job.sweep.axes[i];
    std::string values = "[";
    for (std::size_t k = 0; k < a.values.size(); ++k) values += (k ? ", " : "") + shortest(a.values[k]);
    line(t, "sweep.axes[" + std::to_string(i) + "]", "{ key = " + quoted(a.key) + ", values = " + values + "] }");
  }
  // Sweeps beyond the grid, and [sensitivity] (io/study_spec.hpp).
  auto axis_values = [&](const SweepAxis& a) {
    std::string values = "[";
    for (std::size_t k = 0; k < a.values.size(); ++k) values += (k ? ", " : "") + shortest(a.values[k]);
    return "{ key = " + quoted(a.key) + ", values = " + values + "] }";
  };
  auto bounded = [&](const BoundedParameter& b) {
    return "{ key = " + quoted(b.key) + ", lower = " + shortest(b.lower) + ", upper = " + shortest(b.upper) + " }";
  };
  for (std::size_t i = 0; i < job.sweep.zip.size(); ++i)
    line(t, "sweep.zip[" + std::to_string(i) + "]", axis_values(job.sweep.zip[i]));
  if (const auto& s = job.sweep.sampling) {
    line(t, "sweep.sampling", "{ method = " + quoted(word(s->method)) + ", n = " + std::to_string(s->n) +
                                  ", seed = " + std::to_string(s->seed) + ", scramble = " + quoted(word(s->scramble)) + " }");
    for (std::size_t i = 0; i < job.sweep.bounded.size(); ++i)
      line(t, "sweep.axes[" + std::to_string(i) + "]", bounded(job.sweep.bounded[i]));
  }
  if (const auto& p = job.sweep.points) {  // the designs themselves (a CSV lives outside the job text)
    std::string keys = "[";
    for (std::size_t k = 0; k < p->keys.size(); ++k) keys += (k ? ", " : "") + quoted(p->keys[k]);
    std::string values;
    for (double v : p->values) values += shortest(v) + ",";
    char hex[20];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fingerprint_hash(values)));
    line(t, "sweep.points", "{ keys = " + keys + "], n = " + std::to_string(p->size()) + ", values_fnv1a = " + quoted(hex) + " }");
  }
  if (const auto& s = job.sensitivity; s.present) {
    line(t, "sensitivity.method", quoted(word(s.method)));
    line(t, "sensitivity.n", std::to_string(s.n));
    line(t, "sensitivity.seed", std::to_string(s.seed));
    line(t, "sensitivity.bootstrap", std::to_string(s.bootstrap));
    line(t, "sensitivity.confidence", shortest(s.confidence));
    line(t, "sensitivity.levels", std::to_string(s.levels));
    line(t, "sensitivity.scramble", quoted(word(s.scramble)));
    line(t, "sensitivity.output", quoted(word(s.output)));
    for (std::size_t i = 0; i < s.parameters.size(); ++i)
      line(t, "sensitivity.parameters[" + std::to_string(i) + "]", bounded(s.parameters[i]));
  }
  const auto tr = job.output.trajectories;
  line(t, "output.trajectories", quoted(word(tr).data()));
  line(t, "output.best", std::to_string(job.output.best));
  line(t, "output.precision", quoted(word(job.output.precision).data()));
  line(t, "output.compression", quoted(word(job.output.compression).data()));
  const OptimizeSpec& o = job.optimize;
  if (o.present) {
    line(t, "optimize.method", quoted(word(o.method)));
    for (std::size_t i = 0; i < o.variables.size(); ++i)
      line(t, "optimize.variables[" + std::to_string(i) + "]",
           "{ key = " + quoted(o.variables[i].key) + ", lower = " + shortest(o.variables[i].lower) +
               ", upper = " + shortest(o.variables[i].upper) + " }");
    line(t, "optimize.best", std::to_string(o.best));
    for (std::size_t s = 0; s < o.starts.size(); ++s) {
      std::string p = "[";
      for (std::size_t k = 0; k < o.starts[s].size(); ++k) p += (k ? ", " : "") + shortest(o.starts[s][k]);
      line(t, "optimize.starts[" + std::to_string(s) + "]", p + "]");
    }
    line(t, "optimize.xtol_rel", shortest(o.xtol_rel));
    line(t, "optimize.ftol_rel", shortest(o.ftol_rel));
    line(t, "optimize.max_evaluations", std::to_string(o.max_evaluations));
  }
  return {fingerprint_hash(t), t};
}

void require_same_version(const std::string& file, std::string_view file_version, int file_format,
                          std::string_view action) {
  if (file_version == PIPEWALKER_VERSION && file_format == kFileFormatVersion) return;
  auto describe = [](std::string_view v, int f) {
    return "pipewalker " + (v.empty() ? std::string("(unknown version)") : std::string(v)) + " (file format " +
           (f > 0 ? std::to_string(f) : std::string("unknown")) + ")";
  };
  throw InputError("'" + file + "' was written by " + describe(file_version, file_format) + "; this is " +
                   describe(PIPEWALKER_VERSION, kFileFormatVersion) + ": refusing to " + std::string(action) +
                   " it; rerun it with this version");
}

}  // namespace pw
