// pipewalker report OUT.h5 [--csv] — a sweep file as a table in the paper's layout.
//   1 axis: key and V. 2 axes: rows = first axis, columns = second, '-' infeasible (Tables 1, 2).
//   3 axes: for each value of the first axis, the best V over the other two and where (Table 3).
//   More axes: one row per design. --csv: long form (key columns, then V; empty V infeasible).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli/commands.hpp"
#include "io/job.hpp"
#include "io/sweep_file.hpp"

namespace pw::cli {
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

void print_csv(const std::vector<std::vector<std::string>>& rows) {
  for (const auto& r : rows) {
    std::string line;
    for (std::size_t j = 0; j < r.size(); ++j) line += (j ? "," : "") + r[j];
    std::printf("%s\n", line.c_str());
  }
}

void run(const ReportOptions& o) {
  const SweepFileContents f = read_sweep_file(o.file);
  const std::size_t d = f.axes.size();
  std::size_t n = 1;
  for (const auto& a : f.axes) n *= a.values.size();
  if (d == 0 || f.V.size() != n) throw InputError(o.file + ": V does not match the axes");
  std::vector<std::vector<std::string>> rows;
  auto csv_v = [](double v) { return std::isfinite(v) ? num(v) : std::string(); };

  if (d == 3) {
    // Best V over axes 2, 3 for each value of axis 1 (ties: first in grid order).
    const std::size_t n1 = f.axes[0].values.size(), n2 = f.axes[1].values.size(), n3 = f.axes[2].values.size();
    rows.push_back({f.axes[0].key, f.axes[1].key, f.axes[2].key, "V"});
    for (std::size_t i = 0; i < n1; ++i) {
      std::size_t best = n;
      for (std::size_t k = i * n2 * n3; k < (i + 1) * n2 * n3; ++k)
        if (std::isfinite(f.V[k]) && (best == n || f.V[k] > f.V[best])) best = k;
      if (best == n) {
        rows.push_back({num(f.axes[0].values[i]), o.csv ? "" : "-", o.csv ? "" : "-", o.csv ? "" : "-"});
      } else {
        const std::size_t r = best - i * n2 * n3;
        rows.push_back({num(f.axes[0].values[i]), num(f.axes[1].values[r / n3]), num(f.axes[2].values[r % n3]),
                        o.csv ? csv_v(f.V[best]) : v3(f.V[best])});
      }
    }
  } else if (d == 2 && !o.csv) {
    const auto& a = f.axes[0];
    const auto& b = f.axes[1];
    std::vector<std::string> head{a.key + " \\ " + b.key};
    for (double x : b.values) head.push_back(num(x));
    rows.push_back(head);
    for (std::size_t i = 0; i < a.values.size(); ++i) {
      std::vector<std::string> r{num(a.values[i])};
      for (std::size_t j = 0; j < b.values.size(); ++j) r.push_back(v3(f.V[i * b.values.size() + j]));
      rows.push_back(r);
    }
  } else {
    // Long form: one row per design, C order.
    std::vector<std::string> head;
    for (const auto& a : f.axes) head.push_back(a.key);
    head.push_back("V");
    rows.push_back(head);
    std::vector<std::size_t> idx(d, 0);
    for (std::size_t k = 0; k < n; ++k) {
      std::vector<std::string> r;
      for (std::size_t j = 0; j < d; ++j) r.push_back(num(f.axes[j].values[idx[j]]));
      r.push_back(o.csv ? csv_v(f.V[k]) : v3(f.V[k]));
      rows.push_back(r);
      for (std::size_t j = d; j-- > 0;) {
        if (++idx[j] < f.axes[j].values.size()) break;
        idx[j] = 0;
      }
    }
  }
  if (o.csv) print_csv(rows);
  else print_table(rows);
}

const CommandRegistration registration(40, "report", [](CLI::App& app) {
  auto o = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand("report", "Print a sweep file as a table in the paper's layout (V in m/s)");
  cmd->add_option("file", o->file, "Sweep HDF5 file (pipewalker sweep or merge)")->required();
  cmd->add_flag("--csv", o->csv, "Comma-separated long form: axis columns then V (empty where infeasible)");
  cmd->callback([o] { run(*o); });
});

}  // namespace
}  // namespace pw::cli
