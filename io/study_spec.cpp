// pipewalker/io/study_spec.cpp — enum words, the points CSV reader, and the job-file tables of
// sampled sweeps, point lists, zipped axes and [sensitivity]; see io/study_spec.hpp.
#include "io/study_spec.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/parameters.hpp"
#include "io/job.hpp"
#include "io/study_parse.hpp"

namespace pw {

namespace {

// The typed readers of one TOML value (io/toml_read.hpp), shared with the job parser.
using namespace toml_read;


std::string trim(std::string_view s) {
  auto b = s.find_first_not_of(" \t\r");
  auto e = s.find_last_not_of(" \t\r");
  return b == std::string_view::npos ? std::string() : std::string(s.substr(b, e - b + 1));
}

}  // namespace

// ---- points CSV --------------------------------------------------------------------------------

PointList parse_points_csv(const std::string& text, const std::string& path) {
  PointList pl;
  pl.source = path;
  pl.resolved_path = path;
  std::vector<const ParameterSpec*> specs;
  std::size_t line_no = 0, pos = 0;
  bool header = false;
  while (pos <= text.size()) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string::npos) eol = text.size();
    std::string_view line(text.data() + pos, eol - pos);
    pos = eol + 1;
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields;
    for (std::size_t p = 0;;) {
      std::size_t c = t.find(',', p);
      fields.push_back(trim(std::string_view(t).substr(p, c == std::string::npos ? std::string::npos : c - p)));
      if (c == std::string::npos) break;
      p = c + 1;
    }
    const std::string at = path + ":" + std::to_string(line_no);
    if (!header) {
      header = true;
      for (std::size_t k = 0; k < fields.size(); ++k) {
        std::string key = fields[k];
        if (key.size() >= 2 && key.front() == '"' && key.back() == '"') key = key.substr(1, key.size() - 2);
        if (key.empty()) throw InputError(at + ": column " + std::to_string(k + 1) + ": empty key in the header");
        const ParameterSpec* spec = find_parameter(key);
        if (!spec)
          throw InputError(at + ": column " + std::to_string(k + 1) + ": unknown key '" + key + "'" + study::nearest_parameter(key) +
                           "; the header names numeric parameters, e.g. robot.l2, gait.s, gait.x2[1]");
        for (const auto& other : pl.keys)
          if (keys_overlap(other, key))
            throw InputError(at + ": column " + std::to_string(k + 1) + ": '" + key + "' overlaps column '" + other + "'");
        pl.keys.push_back(key);
        specs.push_back(spec);
      }
      continue;
    }
    if (fields.size() != pl.keys.size())
      throw InputError(at + ": expected " + std::to_string(pl.keys.size()) + " values (one per header key), got " +
                       std::to_string(fields.size()));
    for (std::size_t k = 0; k < fields.size(); ++k) {
      const std::string& f = fields[k];
      const std::string& key = pl.keys[k];
      errno = 0;
      char* end = nullptr;
      const double x = f.empty() ? 0.0 : std::strtod(f.c_str(), &end);
      if (f.empty() || end != f.c_str() + f.size() || errno == ERANGE || !std::isfinite(x))
        throw InputError(at + ": " + key + ": expected a finite number, got '" + f + "'");
      if (integer_rule(specs[k]->rule) && x != std::floor(x))
        throw InputError(at + ": " + key + ": expected " + std::string(describe_rule(specs[k]->rule)) +
                         " (an integer), got " + f);
      if (auto why = check_value(*specs[k], x)) throw InputError(at + ": " + key + ": " + *why + ", got " + f);
      pl.values.push_back(x);
    }
  }
  if (!header) throw InputError(path + ": empty points file: expected a header line naming the keys, then one design per row");
  if (pl.size() == 0) throw InputError(path + ": no designs: expected one row of numbers per design after the header");
  return pl;
}

PointList read_points_csv(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError("cannot open points file '" + path + "': " + std::strerror(errno));
  std::string text;
  char buf[65536];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
  const bool bad = std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (bad) throw InputError("cannot read points file '" + path + "': " + std::strerror(err));
  return parse_points_csv(text, path);
}

// ---- the job-file tables -----------------------------------------------------------------------

namespace study {
namespace {

const ParameterSpec& parameter(const Context& c, const toml::node& n, std::string_view key, const std::string& name) {
  const ParameterSpec* spec = find_parameter(name);
  if (!spec) c.fail(n, key, "unknown parameter '" + name + "'" + study::nearest_parameter(name));
  return *spec;
}

// { key, lower, upper } over a numeric parameter that takes any number between its bounds.
BoundedParameter bounded(const Context& c, const toml::table& t, const std::string& label, const toml::node& at) {
  fields(c.fail, t, label, {"key", "lower", "upper"});
  for (auto f : {"key", "lower", "upper"})
    if (!t.contains(f)) c.fail(at, label, std::string("missing field '") + f + "' (expected { key = ..., lower = ..., upper = ... })");
  BoundedParameter b;
  b.key = string(c.fail, *t.get("key"), label + ".key");
  const std::string named = label + " (" + b.key + ")";
  const ParameterSpec& spec = parameter(c, *t.get("key"), named + ".key", b.key);
  if (integer_rule(spec.rule)) c.fail(*t.get("key"), named + ".key", "'" + b.key + "' takes whole numbers: it cannot be sampled between bounds");
  b.lower = parameter_value(c.fail, spec, *t.get("lower"), named + ".lower");
  b.upper = parameter_value(c.fail, spec, *t.get("upper"), named + ".upper");
  if (!(b.lower < b.upper))
    c.fail(at, named, "expected lower < upper, got lower = " + number_text(b.lower) + ", upper = " + number_text(b.upper));
  return b;
}

std::uint64_t count(const Context& c, const toml::node& n, const std::string& key) {
  return static_cast<std::uint64_t>(std::min<std::int64_t>(integer(c.fail, n, key, 2), std::int64_t(1) << 40));
}

void apply_sampling(const Context& c, const std::string& key, const toml::node& n, SweepSpec& sweep) {
  const auto& t = table(c.fail, n, key, "{ method = \"sobol\" | \"lhs\" | \"random\", n = ..., seed = ... }");
  fields(c.fail, t, key, {"method", "n", "seed", "scramble"});
  SamplingSpec s;
  if (!t.contains("method")) c.fail(n, key, "missing field 'method' (expected one of " + quoted_list(words<SamplingMethod>()) + ")");
  if (!t.contains("n")) c.fail(n, key, "missing field 'n' (the number of points, >= 2)");
  s.method = word<SamplingMethod>(c.fail, *t.get("method"), key + ".method", words<SamplingMethod>());
  s.n = count(c, *t.get("n"), key + ".n");
  if (s.n > 100'000'000) c.fail(*t.get("n"), key + ".n", "more than 10^8 points");
  if (t.contains("seed")) s.seed = std::uint64_t(integer(c.fail, *t.get("seed"), key + ".seed", 0));
  if (t.contains("scramble")) {
    if (s.method != SamplingMethod::Sobol) c.fail(*t.get("scramble"), key + ".scramble", "only method = \"sobol\" is scrambled");
    s.scramble = word<SobolScramble>(c.fail, *t.get("scramble"), key + ".scramble", words<SobolScramble>());
  }
  sweep.sampling = s;
  sweep.sampling_where = c.where(n.source(), key);
}

// points = "designs.csv" | [ { robot.l2 = 0.2, gait.s = 0.1 }, ... ]
void flatten(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : in_file_order(t)) {
    std::string key = prefix.empty() ? std::string(k->str()) : prefix + "." + std::string(k->str());
    if (v->is_table() && !find_parameter(key)) flatten(*v->as_table(), key, out);
    else out.emplace_back(key, v);
  }
}

void apply_points(const Context& c, const std::string& key, const toml::node& n, SweepSpec& sweep) {
  sweep.points_where = c.where(n.source(), key);
  if (n.is_string()) {
    const std::string file = string(c.fail, n, key);
    if (file.empty()) c.fail(n, key, "expected a CSV file name");
    std::filesystem::path path(file);
    if (path.is_relative() && !c.job_dir.empty()) path = std::filesystem::path(c.job_dir) / path;
    PointList pl = read_points_csv(path.string());
    pl.source = file;
    pl.resolved_path = path.string();
    sweep.points = std::move(pl);
    return;
  }
  const auto& arr = array(c.fail, n, key, "a CSV file name, or an inline list [ { robot.l2 = ..., gait.s = ... }, ... ]");
  if (arr.empty()) c.fail(n, key, "expected at least one design");
  PointList pl;
  pl.source = "inline";
  for (std::size_t r = 0; r < arr.size(); ++r) {
    const std::string rk = key + "[" + std::to_string(r) + "]";
    const auto& t = table(c.fail, arr[r], rk, "a design { KEY = VALUE, ... }");
    std::vector<std::pair<std::string, const toml::node*>> kv;
    flatten(t, "", kv);
    if (r == 0) {
      for (const auto& [k, v] : kv) {
        parameter(c, *v, rk + "." + k, k);
        for (const auto& other : pl.keys)
          if (keys_overlap(other, k)) c.fail(*v, rk + "." + k, "'" + k + "' overlaps '" + other + "'");
        pl.keys.push_back(k);
      }
      if (pl.keys.empty()) c.fail(arr[r], rk, "expected at least one KEY = VALUE");
    }
    if (kv.size() != pl.keys.size()) c.fail(arr[r], rk, "expected the same keys as the first design (" + std::to_string(pl.keys.size()) + ")");
    for (std::size_t col = 0; col < pl.keys.size(); ++col) {
      auto it = std::find_if(kv.begin(), kv.end(), [&](const auto& e) { return e.first == pl.keys[col]; });
      if (it == kv.end()) c.fail(arr[r], rk, "missing '" + pl.keys[col] + "' (every design names the first design's keys)");
      pl.values.push_back(parameter_value(c.fail, *find_parameter(pl.keys[col]), *it->second, rk + "." + pl.keys[col]));
    }
  }
  sweep.points = std::move(pl);
}

void apply_zip(const Context& c, const std::string& key, const toml::node& n, SweepSpec& sweep) {
  const auto& arr = array(c.fail, n, key, "an array of axes { key = ..., values = [...] } that vary together");
  if (arr.size() < 2) c.fail(n, key, "expected at least two axes that vary together");
  sweep.zip.clear();
  sweep.zip_where = c.where(n.source(), key);
  for (std::size_t i = 0; i < arr.size(); ++i) {
    std::string ak = key + "[" + std::to_string(i) + "]";
    const auto& t = table(c.fail, arr[i], ak, "{ key = ..., values = [...] }");
    fields(c.fail, t, ak, {"key", "values"});
    if (!t.contains("key") || !t.contains("values")) c.fail(arr[i], ak, "expected { key = ..., values = [...] }");
    SweepAxis axis;
    axis.key = string(c.fail, *t.get("key"), ak + ".key");
    ak += " (" + axis.key + ")";
    const ParameterSpec& spec = parameter(c, *t.get("key"), ak + ".key", axis.key);
    for (const auto& other : sweep.zip)
      if (keys_overlap(other.key, axis.key)) c.fail(*t.get("key"), ak + ".key", "'" + axis.key + "' overlaps zipped axis '" + other.key + "'");
    const auto& vals = array(c.fail, *t.get("values"), ak + ".values", "an array of numbers");
    if (vals.empty()) c.fail(*t.get("values"), ak + ".values", "expected at least one value");
    for (std::size_t j = 0; j < vals.size(); ++j) axis.values.push_back(parameter_value(c.fail, spec, vals[j], ak + ".values"));
    if (!sweep.zip.empty() && axis.values.size() != sweep.zip[0].values.size())
      c.fail(*t.get("values"), ak + ".values",
             "zipped axes vary together: expected " + std::to_string(sweep.zip[0].values.size()) + " values (as " +
                 sweep.zip[0].key + "), got " + std::to_string(axis.values.size()));
    sweep.zip.push_back(std::move(axis));
  }
}

// ---- [sensitivity], one key at a time ----

SensitivitySpec& sensitivity(Job& job) {
  job.sensitivity.present = true;
  return job.sensitivity;
}

void apply_parameters(const Context& c, const std::string& key, const toml::node& n, SensitivitySpec& s) {
  const auto& arr = array(c.fail, n, key, "an array of { key = ..., lower = ..., upper = ... }");
  s.parameters.clear();
  for (std::size_t i = 0; i < arr.size(); ++i) {
    const std::string vk = key + "[" + std::to_string(i) + "]";
    BoundedParameter b = bounded(c, table(c.fail, arr[i], vk, "{ key = ..., lower = ..., upper = ... }"), vk, arr[i]);
    for (const auto& other : s.parameters)
      if (keys_overlap(other.key, b.key)) c.fail(arr[i], vk, "'" + b.key + "' overlaps parameter '" + other.key + "'");
    s.parameters.push_back(std::move(b));
  }
  s.parameters_where = c.where(n.source(), key);
}

std::string or_list(std::span<const std::string_view> words) { return "one of " + quoted_list(words); }

// The keys of the study tables: the only list of them. The job parser knows them from here,
// applies them through `apply`, and `pipewalker keys` / pw.keys() list them with these units,
// defaults (from the specs' initialisers) and descriptions.
std::vector<Key> make_keys() {
  const SamplingSpec sa{};
  const SensitivitySpec se{};
  using C = const Context&;
  using K = const std::string&;
  using N = const toml::node&;
  return {
      {"sweep.sampling", "", "",
       "a sampled set instead of a grid: { method = M, n = N, seed = S, scramble = W }; method " +
           or_list(words<SamplingMethod>()) + "; n points (an integer >= 2); seed (default " + std::to_string(sa.seed) +
           "); scramble (sobol only) " + or_list(words<SobolScramble>()) + " (default " + quoted(word(sa.scramble)) +
           "); every axis then { key = K, lower = A, upper = B }",
       [](C c, K k, N n, Job& j) { apply_sampling(c, k, n, j.sweep); }},
      {"sweep.points", "", "",
       "a list of designs instead of a grid: a CSV file (relative to the job file; a header naming numeric keys, "
       "one design per row) or an inline array [ { KEY = VALUE, ... }, ... ]",
       [](C c, K k, N n, Job& j) { apply_points(c, k, n, j.sweep); }},
      {"sweep.zip", "", "",
       "axes that vary together, one more grid dimension after the axes: array of { key = K, values = [...] }, "
       "all of one length",
       [](C c, K k, N n, Job& j) { apply_zip(c, k, n, j.sweep); }},
      {"sensitivity.method", "", quoted(word(se.method)),
       "pipewalker sensitivity: " + or_list(words<SensitivityMethod>()) +
           " (sobol: Saltelli sampling, first-order S1 and total ST indices; morris: elementary effects mu*, mu, sigma)",
       [](C c, K k, N n, Job& j) { sensitivity(j).method = word<SensitivityMethod>(c.fail, n, k, words<SensitivityMethod>()); }},
      {"sensitivity.n", "1", std::to_string(se.n),
       "sobol: base samples N (N (d + 2) designs); morris: trajectories r (r (d + 1) designs); an integer >= 2, at most 10^7",
       [](C c, K k, N n, Job& j) {
         auto& s = sensitivity(j);
         s.n = count(c, n, k);
         if (s.n > 10'000'000) c.fail(n, k, "more than 10^7 base samples");
       }},
      {"sensitivity.seed", "1", std::to_string(se.seed), "seed of the samples (and of the bootstrap); an integer >= 0",
       [](C c, K k, N n, Job& j) { sensitivity(j).seed = std::uint64_t(integer(c.fail, n, k, 0)); }},
      {"sensitivity.bootstrap", "1", std::to_string(se.bootstrap),
       "bootstrap resamples for the confidence intervals: 0 (no intervals) or an integer >= 2",
       [](C c, K k, N n, Job& j) {
         auto& s = sensitivity(j);
         s.bootstrap = int(std::min<std::int64_t>(integer(c.fail, n, k, 0), 1'000'000));
         if (s.bootstrap == 1) c.fail(n, k, "expected 0 (no intervals) or at least 2 resamples, got 1");
       }},
      {"sensitivity.confidence", "1", toml_text(se.confidence), "level of the confidence intervals, in (0, 1)",
       [](C c, K k, N n, Job& j) {
         auto& s = sensitivity(j);
         s.confidence = number(c.fail, n, k);
         if (!(s.confidence > 0 && s.confidence < 1))
           c.fail(n, k, "expected a level in (0, 1), e.g. 0.95, got " + number_text(s.confidence));
       }},
      {"sensitivity.levels", "1", std::to_string(se.levels), "morris: grid levels p; an even integer >= 2",
       [](C c, K k, N n, Job& j) {
         auto& s = sensitivity(j);
         s.levels = int(std::min<std::int64_t>(integer(c.fail, n, k, 2), 1000));
         if (s.levels % 2) c.fail(n, k, "expected an even number of levels, got " + std::to_string(s.levels));
       }},
      {"sensitivity.scramble", "", quoted(word(se.scramble)),
       "sobol: scrambling of the Sobol sequence, " + or_list(words<SobolScramble>()),
       [](C c, K k, N n, Job& j) { sensitivity(j).scramble = word<SobolScramble>(c.fail, n, k, words<SobolScramble>()); }},
      {"sensitivity.output", "", quoted(word(se.output)),
       "what is analysed: " + or_list(words<SensitivityOutput>()) +
           " (V with designs that cannot walk counted as 0; V over walking designs only; the 0/1 indicator of a "
           "walking design)",
       [](C c, K k, N n, Job& j) { sensitivity(j).output = word<SensitivityOutput>(c.fail, n, k, words<SensitivityOutput>()); }},
      {"sensitivity.parameters", "", "",
       "the parameters analysed (required): array of { key = K, lower = A, upper = B } over numeric keys that take "
       "any number",
       [](C c, K k, N n, Job& j) { apply_parameters(c, k, n, sensitivity(j)); }},
  };
}

const Key* find_key(std::string_view key) {
  for (const auto& k : keys())
    if (k.key == key) return &k;
  return nullptr;
}

}  // namespace

std::span<const Key> keys() {
  static const std::vector<Key> table = make_keys();
  return table;
}
bool owns_key(std::string_view key) { return find_key(key) != nullptr; }

void apply_key(const Context& ctx, const std::string& key, const toml::node& value, Job& job) {
  const Key* k = find_key(key);
  if (!k) throw std::logic_error("io/study_spec: '" + key + "' is not a key of the study tables");
  k->apply(ctx, key, value, job);
}

BoundedParameter bounded_axis(const Context& ctx, const toml::table& t, const std::string& key_label,
                              const toml::node& where_node) {
  return bounded(ctx, t, key_label, where_node);
}

void finish(const Context&, Job& job) {
  SweepSpec& sw = job.sweep;
  const std::string& path = job.path;
  if (sw.sampling) {
    if (!sw.axes.empty())
      throw InputError(sw.sampling_where + ": with sampling every axis is { key, lower, upper }; '" + sw.axes[0].key +
                       "' lists values (a grid axis)");
    if (sw.bounded.empty())
      throw InputError(sw.sampling_where + ": sampling needs axes with bounds: [sweep] axes = [{ key = ..., lower = ..., upper = ... }, ...]");
    if (!sw.zip.empty()) throw InputError(sw.zip_where + ": zip is for grids; it cannot be combined with sampling");
    if (sw.points) throw InputError(sw.points_where + ": give either sampling or points, not both");
  } else if (!sw.bounded.empty()) {
    throw InputError(sw.bounded_where + ": an axis { key, lower, upper } (" + sw.bounded[0].key +
                     ") is sampled: add [sweep] sampling = { method = \"sobol\" | \"lhs\" | \"random\", n = ..., seed = ... }");
  }
  if (sw.points) {
    if (!sw.axes.empty() || !sw.zip.empty())
      throw InputError(sw.points_where + ": points list whole designs; they cannot be combined with axes or zip");
  }
  for (const auto& z : sw.zip)
    for (const auto& a : sw.axes)
      if (keys_overlap(z.key, a.key))
        throw InputError(sw.zip_where + ": zipped '" + z.key + "' overlaps axis '" + a.key + "' (each parameter at most once)");
  auto& s = job.sensitivity;
  if (s.present && s.parameters.empty())
    throw InputError(path + ": [sensitivity]: expected a non-empty 'parameters' array of { key = ..., lower = ..., upper = ... }");
}

}  // namespace study
}  // namespace pw
