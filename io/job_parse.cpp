// pipewalker/io/job_parse.cpp — job files (TOML, toml++) into pw::Job; see io/job.hpp.
//
// Every key goes through one of two tables: a numeric design parameter through core's
// (core/parameters.hpp: find_parameter, check_value), every other key through the key table
// (job/job_keys.hpp), expanded here into one reader per row (io/key_readers.hpp). The parser
// itself only walks the TOML tree, applies --set overrides after the file, and checks at the end
// that the parts of the job fit together.
#include "io/job.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <string_view>

#include <toml++/toml.h>

#include "core/parameters.hpp"
#include "core/speed_limit.hpp"
#include "core/user_keys.hpp"
#include "io/fingerprint.hpp"
#include "io/key_readers.hpp"
#include "io/study_key_readers.hpp"
#include "io/question_readers.hpp"
#include "io/scenario_readers.hpp"
#include "io/text_file.hpp"
#include "io/toml_read.hpp"
#include "job/job_keys.hpp"
#include "job/keys.hpp"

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

using namespace toml_read;
using key_read::unknown_key_hint;

// ---- the key table, expanded into readers ------------------------------------------------------

struct KeyReader {
  std::string_view key;
  void (*read)(const key_read::Context& c, const toml::node& n, Job& job);
};

const std::vector<KeyReader>& key_readers() {
  static const std::vector<KeyReader> readers = {
#define PW_READER(KEY, FIELD, UNIT, RULE, TEXT) \
  KeyReader{KEY, [](const key_read::Context& c, const toml::node& n, Job& j) { key_read::read(c, n, j.FIELD, RULE); }},
      PW_JOB_KEYS(PW_READER)
#undef PW_READER
  };
  return readers;
}

const KeyReader* find_reader(std::string_view key) {
  for (const auto& r : key_readers())
    if (r.key == key) return &r;
  return nullptr;
}

std::string_view table_of(std::string_view key) { return key.substr(0, key.find('.')); }

// A study table named by `table` is in the job (PW_JOB_TABLES); false for other tables.
bool mark_table(Job& job, std::string_view table) {
#define PW_TABLE(TABLE, FIELD) \
  if (table == TABLE) return job.FIELD = true;
  PW_JOB_TABLES(PW_TABLE)
#undef PW_TABLE
  return false;
}

bool is_known_key(std::string_view key) {
  const auto& k = known_job_keys();
  return std::find(k.begin(), k.end(), key) != k.end();
}

bool is_known_table(std::string_view prefix) {
  for (const auto& k : known_job_keys())
    if (k.size() > prefix.size() && k.compare(0, prefix.size(), prefix) == 0 && k[prefix.size()] == '.') return true;
  return false;
}

// Number of per-element rows "KEY[k]" of a whole-array parameter key (0 for scalars).
int array_length(std::string_view key) {
  if (key.find('[') != std::string_view::npos) return 0;
  int n = 0;
  while (find_parameter(std::string(key) + "[" + std::to_string(n) + "]")) ++n;
  return n;
}

std::string trim(std::string s) {
  auto b = s.find_first_not_of(" \t");
  auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// ---- the parser: walks a toml::table and applies every leaf to the Job ------------------------

class JobParser {
 public:
  explicit JobParser(Job& job)
      : job_(job), fail_([this](const toml::source_region& r, std::string_view key) { return where(r, key); }) {}
  JobParser(const JobParser&) = delete;  // fail_ names places through this object
  JobParser& operator=(const JobParser&) = delete;

  void apply_file(const toml::table& root) {
    set_key_.clear();
    // [define] first: its variables are keys the other tables may name, wherever it stands.
    if (const toml::node* d = root.get("define")) apply_key("define", *d, d->source());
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
    if (!is_known_key(key) && !find_parameter(key))
      throw InputError("--set " + key + ": unknown key " + unknown_key_hint(base_key(key)));
    toml::table doc;
    try {
      const std::string doc_text = "v = " + value;
      doc = toml::parse(std::string_view(doc_text), std::string_view("--set"));
    } catch (const toml::parse_error& e) {
      throw InputError("--set " + key + ": malformed value '" + value + "': " + std::string(e.description()) +
                       " (VALUE is TOML: quote strings, e.g. solver.kappa=\"minmax\")");
    }
    if (doc.size() != 1 || !doc.contains("v")) throw InputError("--set " + key + ": malformed value '" + value + "'");
    const toml::node& v = *doc.get("v");
    if (table_of(key) == "sweep") sweep_seen_ = true;
    apply_key(key, v, v.source());
  }

  void finish() {
    set_key_.clear();
    finish_questions(job_);  // [define] evaluated on the design first: the checks below see its values
    check_solver_settings_of_every_design();
    check_sweep();
    check_optimize();
    check_sampled_studies();
    check_scenarios(job_);
  }

 private:
  Job& job_;
  const Fail fail_;      // names the place with where(): the one fail of every message below
  std::string set_key_;  // the override being applied, empty while reading the file
  std::map<std::string, std::string> numbers_given_;  // keys the file gave a number: where
  bool sweep_seen_ = false;

  // "FILE:LINE:COL: KEY" in a file, "--set KEY" for an override.
  std::string where(const toml::source_region& r, std::string_view key) const {
    if (!set_key_.empty()) {
      std::string w = "--set " + set_key_;
      if (key != set_key_) w += ": " + std::string(key);
      return w;
    }
    std::string w = job_.path;
    if (r.begin.line > 0) {  // appended piece by piece: GCC 12's -Wrestrict false positive (bug 105329) on a + chain
      w.append(":").append(std::to_string(r.begin.line)).append(":").append(std::to_string(r.begin.column));
    }
    return w.append(": ").append(key);
  }

  void walk(const toml::table& t, const std::string& prefix) {
    for (const auto& [kp, vp] : in_file_order(t)) {  // the first problem in the file is the one reported
      const toml::key& k = *kp;
      const toml::node& v = *vp;
      std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
      if (prefix.empty() && key == "define") continue;  // read first (apply_file)
      if (prefix.empty()) {
        mark_table(job_, key);  // [optimize] alone is an optimisation to describe (finish() says what is missing)
        if (key == "sweep") sweep_seen_ = true;
      }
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

  void apply_key(const std::string& key, const toml::node& n, const toml::source_region& key_region) {
    if (const KeyReader* r = find_reader(key)) {
      r->read({fail_, key, std::filesystem::path(job_.path).parent_path().string()}, n, job_);
      mark_table(job_, table_of(key));
      return;
    }
    apply_parameter(key, n, key_region);
  }

  void apply_parameter(const std::string& key, const toml::node& n, const toml::source_region& key_region) {
    const ParameterSpec* spec = find_parameter(key);
    if (!spec) throw InputError(where(key_region, key) + ": not a numeric parameter " + unknown_key_hint(base_key(key)));
    // [define]: a string derives the key (io/question_readers.hpp); a define.* key is a variable.
    if (n.is_string()) {
      if (const auto it = numbers_given_.find(std::string(base_key(key))); it != numbers_given_.end() && set_key_.empty())
        throw InputError(where(n.source(), key) + ": '" + key + "' is given a number (" + it->second +
                         ") and an expression; a key is either derived or given a value, not both");
      add_definition(job_, key, *n.value<std::string>(), where(n.source(), key));
      return;
    }
    if (is_user_key(key)) {
      set_user_variable(job_, key, parameter_value(fail_, *spec, n, key), where(n.source(), key));
      return;
    }
    refuse_value_of_derived(job_, key, where(n.source(), key));
    if (set_key_.empty()) numbers_given_.emplace(std::string(base_key(key)), where(n.source(), key));
    const int len = array_length(key);
    if (len > 0 && n.is_array()) {
      // One value per pair (1,2), (3,4), (5,6), (7,8).
      const auto& arr = *n.as_array();
      if (static_cast<int>(arr.size()) != len)
        fail_(n, key, "expected a number or an array of exactly " + std::to_string(len) + " numbers, got an array of " +
                          std::to_string(arr.size()));
      for (int k = 0; k < len; ++k) {
        const std::string ek = key + "[" + std::to_string(k) + "]";
        const ParameterSpec* es = find_parameter(ek);
        es->set(job_.design, parameter_value(fail_, *es, arr[static_cast<std::size_t>(k)], ek));
      }
      return;
    }
    if (len > 0 && !n.is_number())
      fail_(n, key, "expected a number or an array of exactly " + std::to_string(len) + " numbers, " + got(n));
    spec->set(job_.design, parameter_value(fail_, *spec, n, key));
  }

  // ---- the parts of the job together ----

  // Solver settings that cannot give an honest V (core: check_solver_settings), for the design
  // and for every value of a sweep axis that enters them.
  void check_solver_settings_of_every_design() const {
    auto check = [&](const Design& d, const std::string& at) {
      if (auto p = check_solver_settings(d)) throw InputError(at + ": " + p->key + ": " + p->why);
    };
    check(job_.design, job_.path);
    for (const auto& ax : job_.sweep.axes)
      if (ax.key.starts_with("solver.") || ax.key == "gait.tau_ratio" || ax.key == "gait.s")
        for (double v : ax.values) {
          Design d = job_.design;
          find_parameter(ax.key)->set(d, v);
          check(d, job_.path + ": [sweep] " + ax.key + " = " + number_text(v));
        }
  }

  // The [sweep] parts fit together: grid axes with zip; bounded axes with sampling; points alone.
  void check_sweep() const {
    const SweepSpec& sw = job_.sweep;
    if (sw.sampling) {
      if (!sw.axes.empty())
        throw InputError(sw.sampling_where + ": with sampling every axis is { key, lower, upper }; '" + sw.axes[0].key +
                         "' lists values (a grid axis)");
      if (sw.bounded.empty())
        throw InputError(sw.sampling_where +
                         ": sampling needs axes with bounds: [sweep] axes = [{ key = ..., lower = ..., upper = ... }, ...]");
      if (!sw.zip.empty()) throw InputError(sw.zip_where + ": zip is for grids; it cannot be combined with sampling");
      if (sw.points) throw InputError(sw.points_where + ": give either sampling or points, not both");
    } else if (!sw.bounded.empty()) {
      throw InputError(sw.bounded_where + ": an axis { key, lower, upper } (" + sw.bounded[0].key +
                       ") is sampled: add [sweep] sampling = { method = \"sobol\" | \"lhs\" | \"random\", n = ..., seed = ... }");
    }
    if (sweep_seen_ && !sw.present())
      throw InputError(job_.path + ": [sweep]: expected a non-empty 'axes' array of "
                       "{ key = ..., values = [...] } or { key = ..., from = ..., to = ..., step = ... }"
                       " (or sampling = { ... } with axes { key, lower, upper }, or points = ...)");
    if (sw.points && (!sw.axes.empty() || !sw.zip.empty()))
      throw InputError(sw.points_where + ": points list whole designs; they cannot be combined with axes or zip");
    for (const auto& z : sw.zip)
      for (const auto& a : sw.axes)
        if (keys_overlap(z.key, a.key))
          throw InputError(sw.zip_where + ": zipped '" + z.key + "' overlaps axis '" + a.key + "' (each parameter at most once)");
  }

  // [sensitivity] and [uncertainty]: parameters given (a [sensitivity] without them takes the
  // [uncertainty] parameters: the sensitivity of the same inputs), and an output the design can give.
  void check_sampled_studies() {
    SensitivitySpec& sens = job_.sensitivity;
    const UncertaintySpec& unc = job_.uncertainty;
    if (unc.present && unc.parameters.empty())
      throw InputError(job_.path + ": [uncertainty]: expected a non-empty 'parameters' array of { key = ..., lower = ..., "
                       "upper = ... } or { key = ..., distribution = ..., ... }");
    if (sens.present && sens.parameters.empty()) {
      if (!unc.present)
        throw InputError(job_.path + ": [sensitivity]: expected a non-empty 'parameters' array of { key = ..., lower = ..., upper = ... }");
      sens.parameters = unc.parameters;
    }
    const bool scan = job_.design.solver.mode == SpeedMode::Scan;
    auto exact_only = [&](bool present, const std::string& table, const std::string& output) {
      if (present && scan && output.starts_with("V_exact"))
        throw InputError(job_.path + ": [" + table + "] output = \"" + output +
                         "\": V_exact needs solver.mode = \"exact\" (the scan finds V only); choose output = \"V\"");
    };
    exact_only(sens.present, "sensitivity", sens.output);
    exact_only(unc.present, "uncertainty", unc.output);
  }

  void check_optimize() const {
    const auto& opt = job_.optimize;
    if (!opt.present) return;
    if (opt.variables.empty())
      throw InputError(job_.path + ": [optimize]: expected a non-empty 'variables' array of { key = ..., lower = ..., upper = ... }");
    for (std::size_t s = 0; s < opt.starts.size(); ++s) {
      const auto& p = opt.starts[s];
      if (p.size() != opt.variables.size())
        throw InputError(opt.starts_where + ": start " + std::to_string(s + 1) + " has " + std::to_string(p.size()) +
                         " values, expected " + std::to_string(opt.variables.size()) + " (one per variable)");
      for (std::size_t i = 0; i < p.size(); ++i) {
        const auto& var = opt.variables[i];
        if (p[i] < var.lower || p[i] > var.upper)
          throw InputError(opt.starts_where + ": start " + std::to_string(s + 1) + ": " + var.key + " = " + number_text(p[i]) +
                           " is outside [" + number_text(var.lower) + ", " + number_text(var.upper) + "]");
      }
    }
  }
};

}  // namespace

Job parse_job(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  Job job;
  job.path = path;
  job.text = std::string(without_bom(text));
  job.overrides = overrides;
  toml::table root;
  try {
    root = toml::parse(std::string_view(job.text), std::string_view(path));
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
  return parse_job(read_text_file(path, "job file", kMaxJobFileBytes), path, overrides);
}

std::uint64_t job_fingerprint(const Job& job) { return resolved_fingerprint(job).hash; }

}  // namespace pw
