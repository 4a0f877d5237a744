// pipewalker/job/keys.cpp — the key table written out; see job/keys.hpp and job/job_keys.hpp.
#include "job/keys.hpp"

#include <algorithm>
#include <cmath>

#include "core/parameters.hpp"
#include "job/job_keys.hpp"
#include "job/question_text.hpp"

namespace pw {
namespace {

std::string table_of(std::string_view key) {
  const auto dot = key.find('.');
  return dot == std::string_view::npos ? std::string() : std::string(key.substr(0, dot));
}

bool is_element_row(std::string_view key) { return key.find('[') != std::string_view::npos; }
bool is_whole_array_row(std::string_view key) {
  return !is_element_row(key) && find_parameter(std::string(key) + "[0]") != nullptr;
}
bool integer_rule(ValueRule r) { return r == ValueRule::Sign || r == ValueRule::PositiveInteger; }

std::string parameter_text(const ParameterSpec& p, double v) {
  return integer_rule(p.rule) ? std::to_string(static_cast<long long>(v)) : toml_text::number(v);
}

// One row of job/job_keys.hpp, expanded: its words and its value in a job.
struct Row {
  std::string_view key, unit, text;
  std::string (*describe)();
  OptText (*value)(const Job&, TextMode);
};

const std::vector<Row>& rows() {
  static const std::vector<Row> table = {
#define PW_ROW(KEY, FIELD, UNIT, RULE, TEXT)                                                          \
  Row{KEY, UNIT, TEXT, [] { return describe_value(Job{}.FIELD, RULE); },                              \
      [](const Job& j, TextMode m) -> OptText { return value_text(j.FIELD, RULE, m); }},
      PW_JOB_KEYS(PW_ROW)
#undef PW_ROW
  };
  return table;
}

// Whether the study table `key` belongs to is in the job (PW_JOB_TABLES); other keys always are.
bool table_present(const Job& job, std::string_view key) {
#define PW_TABLE(TABLE, FIELD) \
  if (table_of(key) == TABLE) return job.FIELD;
  PW_JOB_TABLES(PW_TABLE)
#undef PW_TABLE
  return true;
}

// Keys that name where a result goes or what it is called, not what is computed.
bool computes(std::string_view key) { return key != "title" && key != "output.file"; }

}  // namespace

std::vector<JobKey> job_keys() {
  std::vector<JobKey> keys;
  const Design d{};
  const Job dj{};
  for (const auto& p : parameter_table()) {
    JobKey k;
    k.key = p.key;
    k.unit = p.unit;
    const double v = p.get(d);
    if (std::isfinite(v)) k.default_value = parameter_text(p, v);
    k.description = std::string(p.description) + "; " + std::string(describe_rule(p.rule));
    if (is_whole_array_row(p.key)) k.description += ", or an array of 4 (pairs (1,2) .. (7,8))";
    k.table = table_of(p.key);
    k.numeric = true;
    keys.push_back(std::move(k));
  }
  for (const Row& r : rows()) {
    const std::string rule = r.describe();
    auto it = std::find_if(keys.begin(), keys.end(), [&](const JobKey& k) { return k.key == r.key; });
    if (it != keys.end()) {  // gait.lift: a number (the parameter row) or a rule word
      it->default_value = r.value(dj, TextMode::Full).value_or("");
      it->description = std::string(r.text) + "; " + rule;
      continue;
    }
    keys.push_back({std::string(r.key), std::string(r.unit), r.value(dj, TextMode::Full).value_or(""),
                    std::string(r.text) + "; " + rule, table_of(r.key), false});
  }
  return keys;
}

const std::vector<std::string>& known_job_keys() {
  static const std::vector<std::string> keys = [] {
    std::vector<std::string> k;
    for (const auto& j : job_keys())
      if (!is_element_row(j.key)) k.push_back(j.key);
    return k;
  }();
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

std::string job_keys_markdown(const std::vector<JobKey>& keys) {
  auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::string out =
      "# Job keys\n\n"
      "Every key a job file, `--set KEY=VALUE` or Python's `pw.Job(set={...})` can name, with its unit, default and "
      "what it takes. Generated from the key table by `pipewalker keys --markdown` (a test checks this file "
      "against it); units are SI throughout.\n";
  std::string table = "\1";
  for (const auto& k : keys) {
    if (k.table != table) {
      table = k.table;
      out += "\n## " + (table.empty() ? std::string("(top level)") : "[" + table + "]") + "\n\n";
      out += "| key | unit | default | description |\n|---|---|---|---|\n";
    }
    out += "| `" + k.key + "` | " + (k.unit.empty() ? "" : cell(k.unit)) + " | " +
           (k.default_value.empty() ? "" : "`" + cell(k.default_value) + "`") + " | " + cell(k.description) + " |\n";
  }
  return out;
}

std::string resolved_job_text(const Job& job, TextMode mode, bool computed_only) {
  std::string t;
  const Design& d = job.design;
  for (const auto& p : parameter_table()) {
    if (is_element_row(p.key) || p.key == "gait.lift") continue;  // elements: with their array; lift: its row
    if (job.define.definition_of(p.key)) {  // derived ([define]): its expression, not its value; other elements alone
      for (int k = 0; is_whole_array_row(p.key); ++k) {
        const ParameterSpec* e = find_parameter(std::string(p.key) + "[" + std::to_string(k) + "]");
        if (!e) break;
        if (!job.define.definition_of(e->key))
          t.append(toml_text::key(e->key)).append(" = ").append(parameter_text(*e, e->get(d))).append("\n");
      }
      continue;
    }
    if (is_whole_array_row(p.key)) {
      std::string a = "[";
      for (int k = 0;; ++k) {
        const ParameterSpec* e = find_parameter(std::string(p.key) + "[" + std::to_string(k) + "]");
        if (!e) break;
        a += (k ? ", " : "") + parameter_text(*e, e->get(d));
      }
      t.append(p.key).append(" = ").append(a).append("]\n");
      continue;
    }
    const double v = p.get(d);
    if (std::isnan(v)) continue;  // follows other values unless set (a2, b2, I2)
    t.append(p.key).append(" = ").append(parameter_text(p, v)).append("\n");
  }
  for (const Row& r : rows()) {
    if (computed_only && !computes(r.key)) continue;
    if (!table_present(job, r.key)) continue;
    if (const OptText v = r.value(job, mode)) t.append(r.key).append(" = ").append(*v).append("\n");
  }
  return t;
}

}  // namespace pw
