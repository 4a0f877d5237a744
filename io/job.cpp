// pipewalker/io/job.cpp — job files (TOML, toml++) into pw::Job; see io/job.hpp.
//
// Every numeric design key goes through core/parameters.hpp's table (find_parameter,
// check_value); only the non-numeric keys (gait.lift strings, solver.kappa, solver.mode) and
// the study tables ([sweep], [output], [optimize]) are handled here.
#include "io/job.hpp"
#include "io/job_keys.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <string_view>

#include <toml++/toml.h>

#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "io/fingerprint.hpp"
#include "io/study_parse.hpp"
#include "io/toml_read.hpp"

namespace pw {

int range_decimals(double x) {
  if (!std::isfinite(x)) return -1;
  char buf[64];
  for (int d = 0; d <= 15; ++d) {
    std::snprintf(buf, sizeof buf, "%.*f", d, x);
    if (std::strtod(buf, nullptr) == x) return d;
  }
  return -1;
}
namespace {

// ---------------------------------------------------------------------------------------------
// Small helpers

// The typed readers of one TOML value (io/toml_read.hpp), shared with io/study_spec.cpp.
using namespace toml_read;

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

// Array element keys "gait.x2[2]" name the same parameter as "gait.x2" for overlap purposes.
bool has_index(std::string_view key) { return key.find('[') != std::string_view::npos; }

// Number of per-element rows "KEY[k]" of a whole-array parameter key (0 for scalars).
int array_length(std::string_view key) {
  if (has_index(key)) return 0;
  int n = 0;
  while (find_parameter(std::string(key) + "[" + std::to_string(n) + "]")) ++n;
  return n;
}

// Keys handled here rather than through the parameter table: io/job_keys.cpp (special_keys).

// Every key a job may set, in job-file order (array element forms left out).
const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    auto add = [&](std::string_view s) {
      if (std::find(k.begin(), k.end(), s) == k.end()) k.emplace_back(s);
    };
    for (const auto& p : parameter_table())
      if (!has_index(p.key)) add(p.key);
    for (const auto& s : special_keys()) add(s.key);
    for (const auto& s : study::keys()) add(s.key);  // [sweep] sampling/points/zip, [sensitivity]
    return k;
  }();
  return keys;
}

bool is_known_key(std::string_view key) {
  const auto& k = known_keys();
  return std::find(k.begin(), k.end(), key) != k.end();
}

// Whether `prefix` names a table holding known keys ("robot", "drives", "drives.hip").
bool is_known_table(std::string_view prefix) {
  for (const auto& k : known_keys())
    if (k.size() > prefix.size() && k.compare(0, prefix.size(), prefix) == 0 && k[prefix.size()] == '.')
      return true;
  return false;
}

// Every table holding known keys: "robot", "drives", "drives.hip", ...
const std::vector<std::string>& known_tables() {
  static const std::vector<std::string> tables = [] {
    std::vector<std::string> t;
    for (const auto& k : known_keys())
      for (auto dot = k.find('.'); dot != std::string::npos; dot = k.find('.', dot + 1))
        if (std::find(t.begin(), t.end(), k.substr(0, dot)) == t.end()) t.push_back(k.substr(0, dot));
    return t;
  }();
  return tables;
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

// "(did you mean 'robot.l1'? expected one of robot.a, robot.b, ...)"; for a table, the
// suggestion is a table.
std::string unknown_key_hint(std::string_view key, bool table = false) {
  std::string hint = "(";
  std::string near = closest(key, table ? known_tables() : known_keys());
  if (!near.empty()) hint += "did you mean '" + near + "'? ";
  std::string group(key.substr(0, key.find('.')));
  std::vector<std::string> list;
  if (key.find('.') != std::string_view::npos && is_known_table(group)) {
    for (const auto& k : known_keys())
      if (k.compare(0, group.size() + 1, group + ".") == 0) list.push_back(k);
  } else {
    for (const auto& k : known_keys()) {
      std::string g = k.substr(0, k.find('.'));
      if (std::find(list.begin(), list.end(), g) == list.end()) list.push_back(g);
    }
  }
  hint += "expected one of ";
  for (std::size_t i = 0; i < list.size(); ++i) hint += (i ? ", " : "") + list[i];
  return hint + ")";
}

// Why `key` cannot be a sweep axis or an optimisation variable: a key the job knows but that does
// not take a number (solver.mode, gait.lift's words, ...) is named as such, never "did you mean"
// itself; anything else is unknown, with the nearest keys.
std::string not_numeric_parameter(std::string_view key) {
  if (is_known_key(base_key(key)))
    return "'" + std::string(key) + "' is a job key but not a numeric parameter (only number-valued keys such as "
           "robot.l2 or gait.x2[1] can vary; set '" + std::string(key) + "' in the job or with --set instead)";
  return "unknown parameter '" + std::string(key) + "' " + unknown_key_hint(base_key(key));
}

// ---------------------------------------------------------------------------------------------
// The parser: walks a toml::table and applies every leaf to the Job.

class JobParser {
 public:
  explicit JobParser(Job& job)
      : job_(job), fail_([this](const toml::source_region& r, std::string_view key) { return where(r, key); }) {}
  JobParser(const JobParser&) = delete;  // fail_ names places through this object
  JobParser& operator=(const JobParser&) = delete;

  void apply_file(const toml::table& root) {
    set_key_.clear();
    walk(root, "");
  }

  // One "KEY=VALUE" override.
  void apply_override(const std::string& arg) {
    auto eq = arg.find('=');
    std::string key = trim(arg.substr(0, eq));
    set_key_ = key.empty() ? arg : key;
    if (eq == std::string::npos || key.empty())
      throw InputError("--set " + arg + ": expected KEY=VALUE (VALUE in TOML syntax, e.g. robot.l2=0.21)");
    std::string value = trim(arg.substr(eq + 1));
    if (!is_known_key(key) && !find_parameter(key)) {
      throw InputError("--set " + key + ": unknown key " + unknown_key_hint(base_key(key)));
    }
    toml::table doc;
    try {
      const std::string doc_text = "v = " + value;
      doc = toml::parse(std::string_view(doc_text), std::string_view("--set"));
    } catch (const toml::parse_error& e) {
      throw InputError("--set " + key + ": malformed value '" + value + "': " + std::string(e.description()) +
                       " (VALUE is TOML: quote strings, e.g. solver.kappa=\"minmax\")");
    }
    if (doc.size() != 1 || !doc.contains("v"))
      throw InputError("--set " + key + ": malformed value '" + value + "'");
    toml::node& v = *doc.get("v");
    if (key.rfind("optimize.", 0) == 0) job_.optimize.present = true;
    if (key.rfind("sweep.", 0) == 0) sweep_seen_ = true;
    if (key.rfind("sensitivity.", 0) == 0) job_.sensitivity.present = true;
    apply_key(key, v, v.source());
  }

  void finish() {
    set_key_.clear();
    // Solver settings that cannot give an honest V (core: check_solver_settings), for the design
    // and for every value of a sweep axis that enters them.
    auto check_settings = [&](const Design& d, const std::string& at) {
      if (auto p = check_solver_settings(d)) throw InputError(at + ": " + p->key + ": " + p->why);
    };
    check_settings(job_.design, job_.path);
    for (const auto& ax : job_.sweep.axes)
      if (ax.key.starts_with("solver.") || ax.key == "gait.tau_ratio" || ax.key == "gait.s")
        for (double v : ax.values) {
          Design d = job_.design;
          find_parameter(ax.key)->set(d, v);
          check_settings(d, job_.path + ": [sweep] " + ax.key + " = " + number_text(v));
        }
    study::finish(study_context(), job_);
    if (sweep_seen_ && !job_.sweep.present())
      throw InputError(job_.path + ": [sweep]: expected a non-empty 'axes' array of "
                       "{ key = ..., values = [...] } or { key = ..., from = ..., to = ..., step = ... }"
                       " (or sampling = { ... } with axes { key, lower, upper }, or points = ...)");
    auto& opt = job_.optimize;
    if (opt.present) {
      if (opt.variables.empty())
        throw InputError(job_.path + ": [optimize]: expected a non-empty 'variables' array of "
                         "{ key = ..., lower = ..., upper = ... }");
      for (std::size_t s = 0; s < opt.starts.size(); ++s) {
        const auto& p = opt.starts[s];
        if (p.size() != opt.variables.size())
          throw InputError(starts_where_ + ": start " + std::to_string(s + 1) + " has " +
                           std::to_string(p.size()) + " values, expected " +
                           std::to_string(opt.variables.size()) + " (one per variable)");
        for (std::size_t i = 0; i < p.size(); ++i) {
          const auto& var = opt.variables[i];
          if (p[i] < var.lower || p[i] > var.upper)
            throw InputError(starts_where_ + ": start " + std::to_string(s + 1) + ": " + var.key +
                             " = " + number_text(p[i]) + " is outside [" + number_text(var.lower) + ", " +
                             number_text(var.upper) + "]");
        }
      }
    }
  }

 private:
  Job& job_;
  const Fail fail_;      // names the place with where(): the one fail of every message below
  std::string set_key_;  // the override being applied, empty while reading the file
  bool sweep_seen_ = false;
  std::string starts_where_;

  static std::string trim(std::string s) {
    auto b = s.find_first_not_of(" \t");
    auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  }

  // What io/study_spec.cpp needs to name places and find files next to the job.
  study::Context study_context() const {
    return {fail_, std::filesystem::path(job_.path).parent_path().string()};
  }

  // "FILE:LINE:COL: KEY" in a file, "--set KEY" for an override.
  std::string where(const toml::source_region& r, std::string_view key) const {
    if (!set_key_.empty()) {
      std::string w = "--set " + set_key_;
      if (key != set_key_) w += ": " + std::string(key);
      return w;
    }
    std::string w = job_.path;
    if (r.begin.line > 0) w += ":" + std::to_string(r.begin.line) + ":" + std::to_string(r.begin.column);
    return w + ": " + std::string(key);
  }

  void walk(const toml::table& t, const std::string& prefix) {
    for (const auto& [kp, vp] : in_file_order(t)) {  // the first problem in the file is the one reported
      const toml::key& k = *kp;
      const toml::node& v = *vp;
      std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (prefix.empty() && key == "optimize") job_.optimize.present = true;
      if (prefix.empty() && key == "sweep") sweep_seen_ = true;
      if (prefix.empty() && key == "sensitivity") job_.sensitivity.present = true;
      if (is_known_key(key) || find_parameter(key)) {
        apply_key(key, v, k.source());
      } else if (is_known_table(key)) {
        if (!v.is_table()) fail_(v, key, "expected a table, " + got(v));
        walk(*v.as_table(), key);
      } else {
        throw InputError(where(k.source(), key) + ": unknown " + (v.is_table() ? "table " : "key ") +
                         unknown_key_hint(key, v.is_table()));
      }
    }
  }

  const ParameterSpec& numeric_spec(const std::string& key, const toml::source_region& key_region) const {
    const ParameterSpec* spec = find_parameter(key);
    if (!spec) {
      throw InputError(where(key_region, key) + ": not a numeric parameter " + unknown_key_hint(base_key(key)));
    }
    return *spec;
  }

  // --- keys ---------------------------------------------------------------------------------

  void apply_key(const std::string& key, const toml::node& n, const toml::source_region& key_region) {
    if (key == "title") {
      string(fail_, n, key);
    } else if (key == "gait.lift") {
      apply_lift(n, key);
    } else if (key == "solver.kappa") {
      job_.design.solver.kappa = word<KappaRule>(fail_, n, key, words<KappaRule>());
    } else if (key == "solver.mode") {
      job_.design.solver.mode = word<SpeedMode>(fail_, n, key, words<SpeedMode>());
    } else if (key == "sweep.axes") {
      apply_axes(n, key);
    } else if (study::owns_key(key)) {
      study::apply_key(study_context(), key, n, job_);
    } else if (key.rfind("output.", 0) == 0) {
      apply_output(key, n);
    } else if (key.rfind("optimize.", 0) == 0) {
      apply_optimize(key, n);
    } else {
      apply_parameter(key, n, key_region);
    }
  }

  void apply_parameter(const std::string& key, const toml::node& n, const toml::source_region& key_region) {
    const ParameterSpec& spec = numeric_spec(key, key_region);
    int len = array_length(key);
    if (len > 0 && n.is_array()) {
      // One value per pair (1,2), (3,4), (5,6), (7,8).
      const auto& arr = *n.as_array();
      if (static_cast<int>(arr.size()) != len)
        fail_(n, key, "expected a number or an array of exactly " + std::to_string(len) + " numbers, got an array of " +
                         std::to_string(arr.size()));
      for (int k = 0; k < len; ++k) {
        std::string ek = key + "[" + std::to_string(k) + "]";
        const ParameterSpec* es = find_parameter(ek);
        es->set(job_.design, parameter_value(fail_, *es, arr[static_cast<std::size_t>(k)], ek));
      }
      return;
    }
    if (len > 0 && !n.is_number())
      fail_(n, key, "expected a number or an array of exactly " + std::to_string(len) + " numbers, " + got(n));
    spec.set(job_.design, parameter_value(fail_, spec, n, key));
  }

  // gait.lift: a number [m] (Delta fixed), "min" (0.5 min(h-l1, h-l2), docs/MODEL.md#swing-height)
  // or "max" (0.5 max(h-l1, h-l2), as printed in (3.11)'s text).
  void apply_lift(const toml::node& n, const std::string& key) {
    if (n.is_string()) {
      job_.design.lift_rule = word<LiftRule>(fail_, n, key, std::span(words<LiftRule>()).first(2));  // "fixed" is a number
      return;
    }
    if (!n.is_number()) fail_(n, key, "expected a number [m] or \"min\" or \"max\", " + got(n));
    const ParameterSpec& spec = numeric_spec(key, n.source());  // the table's row sets Fixed
    spec.set(job_.design, parameter_value(fail_, spec, n, key));
  }

  void apply_output(const std::string& key, const toml::node& n) {
    auto& out = job_.output;
    if (key == "output.file") {
      out.file = string(fail_, n, key);
      if (out.file.empty()) fail_(n, key, "expected a non-empty file name");
    } else if (key == "output.trajectories") {
      out.trajectories = word<TrajectoryOutput>(fail_, n, key, words<TrajectoryOutput>());
    } else if (key == "output.best") {
      out.best = static_cast<int>(std::min<std::int64_t>(integer(fail_, n, key, 1), 1 << 30));
    } else if (key == "output.precision") {
      out.precision = word<TrajectoryPrecision>(fail_, n, key, words<TrajectoryPrecision>());
    } else if (key == "output.compression") {
      out.compression = word<TrajectoryCompression>(fail_, n, key, words<TrajectoryCompression>());
    }
  }

  void apply_optimize(const std::string& key, const toml::node& n) {
    auto& opt = job_.optimize;
    opt.present = true;
    if (key == "optimize.method") {
      opt.method = word<OptimizeMethod>(fail_, n, key, words<OptimizeMethod>());
    } else if (key == "optimize.best") {
      opt.best = static_cast<int>(std::min<std::int64_t>(integer(fail_, n, key, 1), 1 << 30));
    } else if (key == "optimize.max_evaluations") {
      opt.max_evaluations = static_cast<int>(std::min<std::int64_t>(integer(fail_, n, key, 1), 1 << 30));
    } else if (key == "optimize.xtol_rel" || key == "optimize.ftol_rel") {
      double x = number(fail_, n, key);
      if (x < 0) fail_(n, key, "expected a number >= 0, got " + number_text(x));
      (key == "optimize.xtol_rel" ? opt.xtol_rel : opt.ftol_rel) = x;
    } else if (key == "optimize.variables") {
      apply_variables(n, key);
    } else if (key == "optimize.starts") {
      starts_where_ = where(n.source(), key);
      const auto& arr = array(fail_, n, key, "an array of points (arrays of numbers, one per variable)");
      opt.starts.clear();
      for (std::size_t s = 0; s < arr.size(); ++s) {
        std::string sk = key + "[" + std::to_string(s) + "]";
        const auto& p = array(fail_, arr[s], sk, "an array of numbers (one per variable)");
        std::vector<double> point;
        for (std::size_t i = 0; i < p.size(); ++i) point.push_back(number(fail_, p[i], sk + "[" + std::to_string(i) + "]"));
        opt.starts.push_back(std::move(point));
      }
    }
  }

  void apply_variables(const toml::node& n, const std::string& key) {
    const auto& arr = array(fail_, n, key, "an array of { key = ..., lower = ..., upper = ... }");
    auto& vars = job_.optimize.variables;
    vars.clear();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      std::string vk = key + "[" + std::to_string(i) + "]";
      if (!arr[i].is_table()) fail_(arr[i], vk, "expected { key = ..., lower = ..., upper = ... }, " + got(arr[i]));
      const auto& t = *arr[i].as_table();
      fields(fail_, t, vk, {"key", "lower", "upper"});
      for (auto f : {"key", "lower", "upper"})
        if (!t.contains(f)) fail_(arr[i], vk, std::string("missing field '") + f + "'");
      OptimizeVariable var;
      var.key = string(fail_, *t.get("key"), vk + ".key");
      const ParameterSpec* spec = find_parameter(var.key);
      if (!spec)  // a whole-array key ("gait.x2") is one variable setting all four pairs
        fail_(*t.get("key"), vk + ".key", not_numeric_parameter(var.key));
      var.lower = parameter_value(fail_, *spec, *t.get("lower"), vk + ".lower");
      var.upper = parameter_value(fail_, *spec, *t.get("upper"), vk + ".upper");
      if (!(var.lower < var.upper))
        fail_(arr[i], vk, "expected lower < upper, got [" + number_text(var.lower) + ", " + number_text(var.upper) + "]");
      for (const auto& other : vars)
        if (keys_overlap(other.key, var.key)) fail_(arr[i], vk, "'" + var.key + "' overlaps variable '" + other.key + "'");
      vars.push_back(var);
    }
  }

  void apply_axes(const toml::node& n, const std::string& key) {
    const auto& arr = array(fail_, n, key, "an array of axes { key = ..., values = [...] } or { key = ..., from, to, step }");
    auto& axes = job_.sweep.axes;
    axes.clear();
    job_.sweep.bounded.clear();
    for (std::size_t i = 0; i < arr.size(); ++i) {
      std::string ak = key + "[" + std::to_string(i) + "]";
      if (!arr[i].is_table()) fail_(arr[i], ak, "expected { key = ..., values = [...] } or { key = ..., from, to, step }, " + got(arr[i]));
      const auto& t = *arr[i].as_table();
      if (t.contains("lower") || t.contains("upper")) {  // a sampled axis (io/study_spec.cpp)
        BoundedParameter b = study::bounded_axis(study_context(), t, ak, arr[i]);
        for (const auto& other : job_.sweep.bounded)
          if (keys_overlap(other.key, b.key)) fail_(arr[i], ak, "'" + b.key + "' overlaps axis '" + other.key + "' (each parameter at most once)");
        if (job_.sweep.bounded.empty()) job_.sweep.bounded_where = where(arr[i].source(), ak);
        job_.sweep.bounded.push_back(std::move(b));
        continue;
      }
      fields(fail_, t, ak, {"key", "values", "from", "to", "step", "lower", "upper"});
      if (!t.contains("key")) fail_(arr[i], ak, "missing field 'key'");
      SweepAxis axis;
      axis.key = string(fail_, *t.get("key"), ak + ".key");
      ak += " (" + axis.key + ")";  // name the parameter in every message about this axis
      const ParameterSpec* spec = find_parameter(axis.key);
      if (!spec) fail_(*t.get("key"), ak + ".key", not_numeric_parameter(axis.key));
      for (const auto& other : axes)
        if (keys_overlap(other.key, axis.key))
          fail_(*t.get("key"), ak + ".key", "'" + axis.key + "' overlaps axis '" + other.key + "' (each parameter at most once)");

      bool has_values = t.contains("values");
      bool has_range = t.contains("from") || t.contains("to") || t.contains("step");
      if (has_values == has_range)
        fail_(arr[i], ak, has_values ? "give either 'values' or 'from', 'to', 'step', not both"
                                    : "expected 'values = [...]' or 'from', 'to' and 'step'");
      if (has_values) {
        const auto& vals = array(fail_, *t.get("values"), ak + ".values", "an array of numbers");
        if (vals.empty()) fail_(*t.get("values"), ak + ".values", "expected at least one value");
        for (std::size_t j = 0; j < vals.size(); ++j) {
          const double v = parameter_value(fail_, *spec, vals[j], axis.key);
          for (std::size_t k = 0; k < axis.values.size(); ++k)
            if (axis.values[k] == v)
              fail_(vals[j], ak + ".values[" + std::to_string(j) + "]",
                   "value " + number_text(v) + " appears twice (also values[" + std::to_string(k) + "])");
          axis.values.push_back(v);
        }
      } else {
        for (auto f : {"from", "to", "step"})
          if (!t.contains(f)) fail_(arr[i], ak, std::string("missing field '") + f + "' of the range");
        double from = number(fail_, *t.get("from"), ak + ".from");
        double to = number(fail_, *t.get("to"), ak + ".to");
        double step = number(fail_, *t.get("step"), ak + ".step");
        const toml::node& sn = *t.get("step");
        if (step == 0) fail_(sn, ak + ".step", "must not be 0");
        if ((to - from) * step < 0)
          fail_(sn, ak + ".step", "step " + number_text(step) + " has the wrong sign for from = " + number_text(from) +
                                     " to = " + number_text(to) + " (empty range)");
        axis.values = resolve_range(from, to, step);
        if (axis.values.size() > 10'000'000) fail_(sn, ak + ".step", "range has more than 10^7 points");
        for (double v : axis.values)
          if (auto why = check_value(*spec, v)) fail_(arr[i], axis.key, *why + ", got " + number_text(v) + " in the range");
      }
      axes.push_back(std::move(axis));
    }
  }

  // n = floor((to - from)/step + 1e-9) + 1 points from + k step; `to` inclusive, and a last point
  // within rounding of `to` is set to `to` exactly. Each point is the decimal number a user
  // would write: from + k step rounded to the decimals of from and step (0.13 + 8 x 0.01 is
  // 0.21, not 0.21000000000000002), so files select by value exactly (range_decimals).
  static std::vector<double> resolve_range(double from, double to, double step) {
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
};

}  // namespace

Job parse_job(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  Job job;
  job.path = path;
  job.text = text;
  job.overrides = overrides;
  toml::table root;
  try {
    root = toml::parse(std::string_view(text), std::string_view(path));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw InputError(path + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                     ": malformed TOML: " + std::string(e.description()));
  }
  JobParser parser(job);
  parser.apply_file(root);
  for (const auto& o : overrides) parser.apply_override(o);
  parser.finish();
  return job;
}

Job load_job(const std::string& path, const std::vector<std::string>& overrides) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError("cannot open job file '" + path + "': " + std::strerror(errno));
  std::string text;
  char buf[65536];
  std::size_t got_bytes;
  while ((got_bytes = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, got_bytes);
  bool bad = std::ferror(f) != 0;
  int err = errno;
  std::fclose(f);
  if (bad) throw InputError("cannot read job file '" + path + "': " + std::strerror(err));
  return parse_job(text, path, overrides);
}

std::uint64_t job_fingerprint(const Job& job) { return resolved_fingerprint(job).hash; }

namespace study {
std::string nearest_parameter(std::string_view key) {
  std::vector<std::string> keys;
  for (const auto& p : parameter_table()) keys.emplace_back(p.key);
  const std::string near = closest(key, keys);
  return near.empty() ? std::string() : " (did you mean '" + near + "'?)";
}
}  // namespace study

}  // namespace pw
