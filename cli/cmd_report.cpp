// pipewalker report OUT.h5 [--csv] — a sweep file as a table in the paper's layout.
//   1 axis: key and V. 2 axes: rows = first axis, columns = second, '-' infeasible (Tables 1, 2).
//   3 axes: for each value of the first axis, the best V over the other two and where (Table 3).
//   More axes: one row per design, saying so. --csv, any number of axes: the long form, one row
//   per design: axis values, V, V_exact, status, binding leg, joint, condition and phase (empty
//   where none), with [scenarios] V_exact_mean, worst_scenario and its keys' values, quoted as RFC
//   4180 asks; a sweep over scenarios says so above its table. A file computed by builds for different instruction
//   sets (a merge of such shards) says so in a first line (with --csv: on stderr).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "io/job.hpp"
#include "io/sweep_fields.hpp"
#include "io/sweep_file.hpp"

namespace pw::cli::cmd_report {
namespace {

struct ReportOptions {
  std::string file;
  bool csv = false;
};

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string v3(double v) {
  if (!std::isfinite(v)) return "-";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

void print_table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> w;
  for (const auto& r : rows)
    for (std::size_t j = 0; j < r.size(); ++j) {
      if (w.size() <= j) w.push_back(0);
      w[j] = std::max(w[j], r[j].size());
    }
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t j = 0; j < r.size(); ++j) {
      if (j) line += "  ";
      line += std::string(w[j] - r[j].size(), ' ') + r[j];
    }
    std::printf("%s\n", line.c_str());
  }
}

// One CSV field, quoted as RFC 4180 asks when it holds a comma, quote, line break or edge space.
std::string csv_field(const std::string& v) {
  const bool quote = v.find_first_of(",\"\r\n") != std::string::npos ||
                     (!v.empty() && (v.front() == ' ' || v.back() == ' '));
  if (!quote) return v;
  std::string q = "\"";
  for (char ch : v) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

void print_csv(const std::vector<std::vector<std::string>>& rows) {
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t j = 0; j < r.size(); ++j) {
      if (j) line += ',';
      line += csv_field(r[j]);
    }
    std::printf("%s\n", line.c_str());
  }
}

// The word of a code (flag table), "" for "none".
std::string word(const FlagTable& t, int code) {
  for (std::size_t i = 0; i < t.values.size(); ++i)
    if (t.values[i] == code) return t.meanings[i] == "none" ? std::string() : t.meanings[i];
  return std::to_string(code);
}

// Long form: every design (C order) with its axis values, V, V_exact, status and binding limit.
std::vector<std::vector<std::string>> long_form(const SweepFileContents& f) {
  const SweepColumns& c = f.columns;
  const FlagTable status = status_flags(), joint = joint_flags(), condition = condition_flags();
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> head;
  for (const auto& a : f.axes) head.push_back(a.key);
  for (const auto& v : f.variables) head.push_back(v.key);
  for (const char* h : {"V", "V_exact", "status", "binding_leg", "binding_joint", "binding_condition", "binding_phase"})
    head.emplace_back(h);
  if (!f.scenarios.empty()) {  // [scenarios]: the mean, and which scenario the row's V is from
    head.emplace_back("V_exact_mean");
    head.emplace_back("worst_scenario");
    for (const auto& s : f.scenarios) head.push_back("worst " + s.key);
  }
  rows.push_back(head);
  auto opt = [](double v) { return std::isfinite(v) ? num(v) : std::string(); };
  const std::size_t d = f.axes.size();
  std::vector<std::size_t> idx(d, 0);
  for (std::size_t k = 0; k < c.size(); ++k) {
    std::vector<std::string> r;
    for (std::size_t j = 0; j < d; ++j) r.push_back(num(f.axes[j].values[idx[j]]));
    for (const auto& v : f.variables)  // the value at the index along its coordinate
      for (std::size_t j = 0; j < d; ++j)
        if (f.axes[j].key == v.over) r.push_back(num(v.values[idx[j]]));
    r.push_back(opt(c.V[k]));
    r.push_back(opt(c.V_exact[k]));
    r.push_back(word(status, c.status[k]));
    r.push_back(c.binding_leg[k] > 0 ? std::to_string(c.binding_leg[k]) : std::string());
    r.push_back(word(joint, c.binding_joint[k]));
    r.push_back(word(condition, c.binding_condition[k]));
    r.push_back(opt(c.binding_phase[k]));
    if (!f.scenarios.empty()) {
      r.push_back(opt(c.V_exact_mean[k]));
      r.push_back(std::to_string(c.worst_scenario[k]));
      for (const auto& s : f.scenarios) r.push_back(num(s.values[std::size_t(c.worst_scenario[k])]));
    }
    rows.push_back(r);
    for (std::size_t j = d; j-- > 0;) {
      if (++idx[j] < f.axes[j].values.size()) break;
      idx[j] = 0;
    }
  }
  return rows;
}

void run(const ReportOptions& o) {
  const SweepFileContents f = read_sweep_file(o.file);  // verified: checksums and domains
  const std::vector<double>& V = f.columns.V;
  const std::size_t d = f.axes.size();
  std::size_t n = 1;
  for (const auto& a : f.axes) n *= a.values.size();
  if (d == 0 || V.size() != n) throw InputError(o.file + ": V does not match the axes");
  // Shards of builds for different instruction sets merged (or chunks of one resumed with another
  // build): the values agree within 1e-12 relative, not bit for bit. Said before the table (on
  // stderr with --csv, which stays the table alone).
  if (f.instruction_set.find(", ") != std::string::npos)
    std::fprintf(o.csv ? stderr : stdout,
                 "computed by builds for different instruction sets: %s (results agree within 1e-12 relative, not bit for bit)\n",
                 f.instruction_set.c_str());
  if (o.csv) {
    print_csv(long_form(f));
    return;
  }
  if (!f.scenarios.empty()) {
    std::string keys;
    for (const auto& s : f.scenarios) keys += (keys.empty() ? "" : ", ") + s.key;
    std::printf("V: each design's worst over %zu scenarios of %s (report --csv: V_exact_mean and the worst scenario)\n",
                f.scenarios.front().values.size(), keys.c_str());
  }
  std::vector<std::vector<std::string>> rows;
  if (d == 1 && f.axes[0].key == "design") {  // a sampled set or point list: each design's values
    std::vector<std::string> head{"design"};
    for (const auto& v : f.variables) head.push_back(v.key);
    head.push_back("V");
    rows.push_back(head);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<std::string> r{std::to_string(i)};
      for (const auto& v : f.variables) r.push_back(num(v.values[i]));
      r.push_back(v3(V[i]));
      rows.push_back(r);
    }
  } else if (d == 1) {
    rows.push_back({f.axes[0].key, "V"});
    for (std::size_t i = 0; i < n; ++i) rows.push_back({num(f.axes[0].values[i]), v3(V[i])});
  } else if (d == 2) {
    const auto& a = f.axes[0];
    const auto& b = f.axes[1];
    std::vector<std::string> head{a.key + " \\ " + b.key};
    for (double x : b.values) head.push_back(num(x));
    rows.push_back(head);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      std::vector<std::string> r{num(a.values[i])};
      for (std::size_t j = 0; j < b.values.size(); ++j) r.push_back(v3(V[i * b.values.size() + j]));
      rows.push_back(r);
    }
  } else if (d == 3) {
    // Best V over axes 2, 3 for each value of axis 1 (ties: first in grid order), as Table 3.
    std::printf("best V [m/s] over %s and %s for each %s ('-': none feasible)\n", f.axes[1].key.c_str(),
                f.axes[2].key.c_str(), f.axes[0].key.c_str());
    const std::size_t n1 = f.axes[0].values.size(), n2 = f.axes[1].values.size(), n3 = f.axes[2].values.size();
    rows.push_back({f.axes[0].key, f.axes[1].key, f.axes[2].key, "V"});
    for (std::size_t i = 0; i < n1; ++i) {
      std::size_t best = n;
      for (std::size_t k = i * n2 * n3; k < (i + 1) * n2 * n3; ++k)
        if (std::isfinite(V[k]) && (best == n || V[k] > V[best])) best = k;
      if (best == n) {
        rows.push_back({num(f.axes[0].values[i]), "-", "-", "-"});
      } else {
        const std::size_t r = best - i * n2 * n3;
        rows.push_back({num(f.axes[0].values[i]), num(f.axes[1].values[r / n3]), num(f.axes[2].values[r % n3]), v3(V[best])});
      }
    }
  } else {
    std::printf("%zu axes: one row per design (C order, last axis fastest), V [m/s] ('-': infeasible); "
                "report --csv gives every field\n", d);
    const auto all = long_form(f);
    for (const auto& r : all) rows.push_back(std::vector<std::string>(r.begin(), r.begin() + std::ptrdiff_t(d + 1)));
    for (std::size_t k = 1; k < rows.size(); ++k)
      if (rows[k][d].empty()) rows[k][d] = "-";
      else rows[k][d] = v3(V[k - 1]);
  }
  print_table(rows);
}

const CommandRegistration registration(40, "report", [](CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Print a sweep file as a table in the paper's layout (V in m/s)");
  cmd->add_option("file", o->file, "Sweep HDF5 file (pipewalker sweep or merge)")->required();
  cmd->add_flag("--csv", o->csv, "Comma-separated long form: axis values, V, V_exact, status, binding leg/joint/condition/phase");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli::cmd_report
