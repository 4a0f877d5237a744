#include "io/job_keys.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/design.hpp"
#include "core/parameters.hpp"
#include "io/job.hpp"
#include "io/study_parse.hpp"
#include "io/toml_read.hpp"

namespace pw {
namespace {

using toml_read::quoted;
using toml_read::toml_text;

constexpr std::array<SpecialKey, 17> kSpecial{{
    {"title", "", "free text naming the job (stored in outputs)"},
    {"gait.lift", "m",
     "also \"min\" (default: Delta = 0.5 min(h - l1, h - l2), docs/MODEL.md's correction) or \"max\" (0.5 max(h - l1, "
     "h - l2), as printed)"},
    {"solver.kappa", "",
     "\"quarter\" (kappa1 = 1/4, the paper's tables) or \"minmax\" (kappa1 minimising the largest normal force)"},
    {"solver.mode", "", "\"exact\" (closed-form first roots) or \"scan\" (the paper's scan over v = dv, 2 dv, ...)"},
    {"sweep.axes", "",
     "array of { key = K, values = [...] } or { key = K, from = A, to = B, step = D }; the Cartesian product, last "
     "axis fastest"},
    {"output.file", "", "output HDF5 file (default results/<job file stem>.h5)"},
    {"output.trajectories", "", "which steps a sweep stores: \"none\", \"best\" or \"all\""},
    {"output.best", "1", "K for trajectories = \"best\": the K designs of highest V"},
    {"output.precision", "", "stored trajectory values: \"float64\" (default, bit for bit as simulate) or \"float32\""},
    {"output.compression", "",
     "trajectory chunks: \"gzip\" (default, any HDF5 reader) or \"lz4\" (faster; needs the H5Z-LZ4 plugin)"},
    {"optimize.method", "", "NLopt method: \"cobyla\", \"neldermead\", \"bobyqa\" or \"sbplx\""},
    {"optimize.variables", "", "array of { key = K, lower = A, upper = B } over numeric keys"},
    {"optimize.best", "1", "starts taken from a sweep file (--from): its best K designs"},
    {"optimize.starts", "", "listed start points, arrays of one value per variable"},
    {"optimize.xtol_rel", "1", "NLopt relative tolerance on the variables"},
    {"optimize.ftol_rel", "1", "NLopt relative tolerance on V_exact"},
    {"optimize.max_evaluations", "1", "evaluations per start, at most"},
}};

std::string table_of(std::string_view key) {
  const auto dot = key.find('.');
  return dot == std::string_view::npos ? std::string() : std::string(key.substr(0, dot));
}

// Defaults of the special keys, from the structs that hold them.
std::string special_default(std::string_view key) {
  const OutputSpec out{};
  const OptimizeSpec opt{};
  const Design d{};
  if (key == "gait.lift") return quoted(word(d.lift_rule));
  if (key == "solver.kappa") return quoted(word(d.solver.kappa));
  if (key == "solver.mode") return quoted(word(d.solver.mode));
  if (key == "output.trajectories")
    return quoted(word(out.trajectories).data());
  if (key == "output.best") return std::to_string(out.best);
  if (key == "output.precision") return quoted(word(out.precision).data());
  if (key == "output.compression") return quoted(word(out.compression).data());
  if (key == "optimize.method") return quoted(word(opt.method));
  if (key == "optimize.best") return std::to_string(opt.best);
  if (key == "optimize.xtol_rel") return toml_text(opt.xtol_rel);
  if (key == "optimize.ftol_rel") return toml_text(opt.ftol_rel);
  if (key == "optimize.max_evaluations") return std::to_string(opt.max_evaluations);
  return "";
}

// The keys of the study tables in `table` (io/study_spec.cpp's table of them).
void add_study_keys(std::vector<JobKey>& keys, std::string_view table) {
  for (const auto& k : study::keys())
    if (table_of(k.key) == table)
      keys.push_back({std::string(k.key), std::string(k.unit), k.default_value, k.description, std::string(table), false});
}

}  // namespace

std::span<const SpecialKey> special_keys() { return kSpecial; }

std::vector<JobKey> job_keys() {
  std::vector<JobKey> keys;
  const Design d{};
  for (const auto& p : parameter_table()) {
    JobKey k;
    k.key = p.key;
    k.unit = p.unit;
    const double v = p.get(d);
    const bool integer = p.rule == ValueRule::Sign || p.rule == ValueRule::PositiveInteger;
    if (std::isfinite(v)) k.default_value = integer ? std::to_string(static_cast<long long>(v)) : toml_text(v);
    k.description = std::string(p.description) + "; " + std::string(describe_rule(p.rule));
    if (p.key == "gait.x2" || p.key == "gait.gamma") k.description += ", or an array of 4 (pairs (1,2) .. (7,8))";
    k.table = table_of(p.key);
    k.numeric = true;
    keys.push_back(std::move(k));
  }
  for (const auto& s : kSpecial) {
    auto it = std::find_if(keys.begin(), keys.end(), [&](const JobKey& k) { return k.key == s.key; });
    if (it != keys.end()) {  // gait.lift: a number (the parameter row) or a rule word
      it->default_value = special_default(s.key);
      it->description += "; " + std::string(s.description);
      continue;
    }
    keys.push_back({std::string(s.key), std::string(s.unit), special_default(s.key), std::string(s.description),
                    table_of(s.key), false});
    if (s.key == "sweep.axes") add_study_keys(keys, "sweep");  // the other ways of a [sweep]
  }
  add_study_keys(keys, "sensitivity");
  return keys;
}

std::string format_job_keys(const std::vector<JobKey>& keys) {
  std::size_t wk = 3, wu = 4, wd = 7;
  for (const auto& k : keys) {
    wk = std::max(wk, k.key.size());
    wu = std::max(wu, k.unit.size());
    wd = std::max(wd, k.default_value.size());
  }
  auto pad = [](const std::string& s, std::size_t w) { return s + std::string(w - std::min(w, s.size()), ' '); };
  std::string out = pad("key", wk) + "  " + pad("unit", wu) + "  " + pad("default", wd) + "  description\n";
  for (const auto& k : keys)
    out += pad(k.key, wk) + "  " + pad(k.unit.empty() ? "-" : k.unit, wu) + "  " +
           pad(k.default_value.empty() ? "-" : k.default_value, wd) + "  " + k.description + "\n";
  return out;
}

}  // namespace pw
