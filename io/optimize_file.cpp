// pipewalker/io/optimize_file.cpp — reading a sweep's best designs; writing /optimum (C layer).
#include "io/optimize_file.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/parameters.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file.hpp"

namespace pw {
namespace {

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

SweepBest read_sweep_best(const std::string& path, int k) {
  // The whole file is read and verified (checksums, domains): a damaged file is refused.
  const SweepFileContents c = read_sweep_file(path, "--from");
  SweepBest out;
  for (const auto& a : c.axes) out.axes.push_back(a.key);
  if (out.axes.empty()) throw InputError(path + ": the sweep has no axes");
  const std::uint64_t n = c.columns.size();
  out.n_designs = n;
  const std::vector<double>& V = c.columns.V;
  const std::vector<double>& Vx = c.columns.V_exact;
  std::vector<std::uint64_t> order;
  for (std::uint64_t i = 0; i < n; ++i)
    if (std::isfinite(V[i])) order.push_back(i);
  auto key = [&](std::uint64_t i) { return std::isfinite(Vx[i]) ? Vx[i] : -1.0; };
  const std::size_t take = std::min<std::size_t>(order.size(), static_cast<std::size_t>(std::max(k, 0)));
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(take), order.end(),
                    [&](std::uint64_t a, std::uint64_t b) {
                      if (V[a] != V[b]) return V[a] > V[b];
                      if (key(a) != key(b)) return key(a) > key(b);
                      return a < b;
                    });
  for (std::size_t r = 0; r < take; ++r) {
    SweepDesign d;
    d.index = order[r];
    d.V = V[d.index];
    d.V_exact = Vx[d.index];
    std::uint64_t rest = d.index;  // C order: the last axis varies fastest
    d.axis_values.resize(c.axes.size());
    for (std::size_t a = c.axes.size(); a-- > 0;) {
      d.axis_values[a] = c.axes[a].values[rest % c.axes[a].values.size()];
      rest /= c.axes[a].values.size();
    }
    out.designs.push_back(std::move(d));
  }
  return out;
}

void write_optimum(hid_t file, const OptimumRecord& r, const Model& model, const StepTrajectory* step) {
  const std::size_t ns = r.start_points.size(), nv = r.variables.size(), ne = r.history_V_exact.size();
  if (r.end_points.size() != ns || r.start_V_exact.size() != ns || r.end_V_exact.size() != ns ||
      r.start_evaluations.size() != ns || r.history_start.size() != ne || r.point.size() != nv || r.units.size() != nv ||
      (!r.history_points.empty() && r.history_points.size() != ne))
    throw std::logic_error("write_optimum: inconsistent record");
  h5::Handle g = h5::create_group(file, "optimum");

  h5::set_attr(g, "method", r.method);
  h5::set_attr(g, "variables", join(r.variables, "\n"));
  h5::set_attr<double>(g, "V_exact", r.V_exact);
  h5::set_attr<double>(g, "V", r.V);
  h5::set_attr<std::int64_t>(g, "evaluations", r.evaluations);
  h5::set_attr<double>(g, "seconds", r.seconds);
  const bool bound = r.binding.named();
  h5::set_attr<std::int64_t>(g, "binding_leg", bound ? r.binding.leg + 1 : 0);
  h5::set_attr<std::int64_t>(g, "binding_joint", bound ? r.binding.joint : -1);
  h5::set_attr<std::int64_t>(g, "binding_condition", bound ? static_cast<int>(r.binding.condition) : 0);
  h5::set_attr<double>(g, "binding_phase", bound ? r.binding.phase : std::nan(""));
  for (std::size_t i = 0; i < nv; ++i) h5::set_attr<double>(g, "point." + r.variables[i], r.point[i]);
  h5::set_attr(g, "starts_from", r.starts_from);
  h5::set_attr<double>(g, "V_exact_mean", r.V_exact_mean);
  h5::set_attr<std::int32_t>(g, "worst_scenario", r.worst_scenario);
  if (!r.scenario_V_exact.empty()) h5::set_attr_array<double>(g, "V_exact_scenario", r.scenario_V_exact);

  // Coordinates: start (0-based), variable (its key), evaluation (0-based, all starts in order).
  std::vector<std::int32_t> starts(ns);
  std::iota(starts.begin(), starts.end(), 0);
  std::vector<std::int64_t> evals(ne);
  std::iota(evals.begin(), evals.end(), std::int64_t{0});
  h5::Handle c_start = h5::write_coordinate<std::int32_t>(g, "start", starts, "1", "start number (0-based)");
  h5::Handle c_var = h5::write_string_coordinate(g, "variable", r.variables, "optimisation variable (parameter key)");
  h5::set_attr(c_var, "variable_units", join(r.units, "\n"));

  const bool same_unit = std::all_of(r.units.begin(), r.units.end(), [&](const std::string& u) { return u == r.units[0]; });
  const std::string point_units = same_unit && nv > 0 ? r.units[0] : "1";
  auto flat = [](const std::vector<std::vector<double>>& rows) {
    std::vector<double> v;
    for (const auto& row : rows) v.insert(v.end(), row.begin(), row.end());
    return v;
  };
  const std::vector<double> sp = flat(r.start_points), ep = flat(r.end_points);
  const hsize_t hs = ns, hv = nv, he = ne;
  auto points = [&](const char* name, const std::vector<double>& v, hsize_t rows, hid_t row_scale, const char* what) {
    h5::Handle d = h5::write_dataset<double>(g, name, {rows, hv}, v.data(), point_units, what);
    if (!same_unit) h5::set_attr(d, "variable_units", join(r.units, "\n"));
    h5::attach(d, row_scale, 0);
    h5::attach(d, c_var, 1);
  };
  points("start_points", sp, hs, c_start, "start of each refinement (as given), per variable");
  points("end_points", ep, hs, c_start, "best feasible point of each refinement; NaN where the start was refused");
  h5::Handle d = h5::write_dataset<double>(g, "start_V_exact", {hs}, r.start_V_exact.data(), "m/s",
                                           "V_exact at each start (moved into the gait constraints if needed); NaN if refused");
  h5::attach(d, c_start, 0);
  d = h5::write_dataset<double>(g, "end_V_exact", {hs}, r.end_V_exact.data(), "m/s",
                                "V_exact at each refinement's end point; NaN if refused");
  h5::attach(d, c_start, 0);
  d = h5::write_dataset<std::int64_t>(g, "start_evaluations", {hs}, r.start_evaluations.data(), "1",
                                      "objective evaluations of each refinement");
  h5::attach(d, c_start, 0);
  if (ne > 0) {
    h5::Handle c_eval = h5::write_coordinate<std::int64_t>(g, "evaluation", evals, "1",
                                                           "objective evaluation, all starts in order");
    d = h5::write_dataset<double>(g, "history_V_exact", {he}, r.history_V_exact.data(), "m/s",
                                  "V_exact at each evaluation; NaN where the point broke the gait constraints");
    h5::attach(d, c_eval, 0);
    d = h5::write_dataset<std::int64_t>(g, "history_start", {he}, r.history_start.data(), "1",
                                        "the start (0-based) each evaluation belongs to");
    h5::attach(d, c_eval, 0);
    if (!r.history_points.empty())
      points("history_points", flat(r.history_points), he, c_eval, "the design vector of each evaluation");
  }
  if (step) {
    h5::Handle sg = h5::create_group(g, "step");
    write_step(sg, model, *step);
  }
}

void write_optimize_file(const std::string& path, bool force, const Job& job, const OptimumRecord& record,
                         const Model& model, const StepTrajectory* step) {
  write_file_atomically(path, force, [&](hid_t file) {
    write_common_attributes(file, "optimize", job);
    write_optimum(file, record, model, step);
  });
}

}  // namespace pw
