// pipewalker/io/optimize_file.cpp — reading a sweep's best designs; writing /optimum (C layer).
#include "io/optimize_file.hpp"

#include <algorithm>
#include <map>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/parameters.hpp"
#include "io/step_file.hpp"
#include "io/file_attributes.hpp"
#include "io/sweep_file.hpp"

namespace pw {
SweepBest read_sweep_best(const std::string& path, int k) {
  // The whole file is read and verified (checksums, domains): a damaged file is refused.
  const SweepFileContents c = read_sweep_file(path, "--from");
  SweepBest out;
  out.axes = c.varied_keys();  // grid axes and the keys of sampled sets, point lists, zip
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
    d.axis_values = c.varied_values(d.index);
    out.designs.push_back(std::move(d));
  }
  return out;
}

GroupData optimum_group(const OptimumRecord& r) {
  const std::size_t ns = r.start_points.size(), nv = r.variables.size(), ne = r.history_V_exact.size();
  if (r.end_points.size() != ns || r.start_V_exact.size() != ns || r.end_V_exact.size() != ns ||
      r.start_evaluations.size() != ns || r.history_start.size() != ne || r.point.size() != nv || r.units.size() != nv ||
      (!r.history_points.empty() && r.history_points.size() != ne))
    throw std::logic_error("write_optimum: inconsistent record");
  GroupData g;
  const bool bound = r.binding.named();
  g.attrs = {{"method", r.method},
             {"variables", join_lines(r.variables)},
             {"V_exact", r.V_exact},
             {"V", r.V},
             {"evaluations", std::int64_t{r.evaluations}},
             {"seconds", r.seconds},
             {"binding_leg", std::int64_t{bound ? r.binding.leg + 1 : 0}},
             {"binding_joint", std::int64_t{bound ? r.binding.joint : -1}},
             {"binding_condition", std::int64_t{bound ? static_cast<int>(r.binding.condition) : 0}},
             {"binding_phase", bound ? r.binding.phase : std::nan("")}};
  for (std::size_t i = 0; i < nv; ++i) g.attrs.push_back({"point." + r.variables[i], r.point[i]});
  g.attrs.push_back({"starts_from", r.starts_from});
  g.attrs.push_back({"objective", r.objective});
  g.attrs.push_back({"sense", r.sense});
  g.attrs.push_back({"objective_value", r.objective_value});
  g.attrs.push_back({"feasible", std::int64_t{r.feasible ? 1 : 0}});
  g.attrs.push_back({"V_exact_mean", r.V_exact_mean});
  g.attrs.push_back({"worst_scenario", std::int32_t{r.worst_scenario}});
  if (!r.scenario_V_exact.empty()) g.attrs.push_back({"V_exact_scenario", r.scenario_V_exact});

  auto described = [](std::string units, std::string long_name, bool no_value = false) {
    Attributes a = {{"units", std::move(units)}, {"long_name", std::move(long_name)}};
    if (no_value) a.push_back({"_FillValue", std::nan("")});  // CF: NaN here means "no value"
    return a;
  };
  // Coordinates: start (0-based), variable (its key), evaluation (0-based, all starts in order).
  std::vector<std::int32_t> starts(ns);
  std::iota(starts.begin(), starts.end(), 0);
  std::vector<std::int64_t> evals(ne);
  std::iota(evals.begin(), evals.end(), std::int64_t{0});
  g.variables.push_back({"start", {"start"}, {ns}, starts, described("1", "start number (0-based)")});
  Attributes var_attrs = described("1", "optimisation variable (parameter key)");
  var_attrs.push_back({"variable_units", join_lines(r.units)});
  g.variables.push_back({"variable", {"variable"}, {nv}, r.variables, var_attrs});

  const bool same_unit = std::all_of(r.units.begin(), r.units.end(), [&](const std::string& u) { return u == r.units[0]; });
  const std::string point_units = same_unit && nv > 0 ? r.units[0] : "1";
  auto flat = [](const std::vector<std::vector<double>>& rows) {
    std::vector<double> v;
    for (const auto& row : rows) v.insert(v.end(), row.begin(), row.end());
    return v;
  };
  auto points = [&](const char* name, std::vector<double> v, std::uint64_t rows, const char* row_dim, const char* what,
                    bool no_value) {
    Attributes a = described(point_units, what, no_value);
    if (!same_unit) a.push_back({"variable_units", join_lines(r.units)});
    g.variables.push_back({name, {row_dim, "variable"}, {rows, nv}, std::move(v), std::move(a)});
  };
  points("start_points", flat(r.start_points), ns, "start", "start of each refinement (as given), per variable", false);
  points("end_points", flat(r.end_points), ns, "start",
         "best feasible point of each refinement; NaN where the start was refused", true);
  g.variables.push_back({"start_V_exact", {"start"}, {ns}, r.start_V_exact,
                         described("m/s", "V_exact at each start (moved into the gait constraints if needed); NaN if refused", true)});
  g.variables.push_back({"end_V_exact", {"start"}, {ns}, r.end_V_exact,
                         described("m/s", "V_exact at each refinement's end point; NaN if refused", true)});
  g.variables.push_back({"start_evaluations", {"start"}, {ns}, r.start_evaluations,
                         described("1", "objective evaluations of each refinement")});
  if (ne > 0) {
    g.variables.push_back({"evaluation", {"evaluation"}, {ne}, evals, described("1", "objective evaluation, all starts in order")});
    g.variables.push_back({"history_V_exact", {"evaluation"}, {ne}, r.history_V_exact,
                           described("m/s", "V_exact at each evaluation; NaN where the point broke the gait constraints", true)});
    g.variables.push_back({"history_start", {"evaluation"}, {ne}, r.history_start,
                           described("1", "the start (0-based) each evaluation belongs to")});
    if (!r.history_points.empty())
      points("history_points", flat(r.history_points), ne, "evaluation", "the design vector of each evaluation", false);
  }
  return g;
}

void write_group(hid_t g, const GroupData& data) {
  write_attributes(g, data.attrs);
  std::map<std::string, h5::Handle> scales;  // coordinates first: a variable named as its one dimension
  auto is_coordinate = [](const GroupVariable& v) { return v.dims.size() == 1 && v.dims[0] == v.name; };
  for (const GroupVariable& v : data.variables) {
    if (!is_coordinate(v)) continue;
    h5::Handle d = std::visit(
        [&](const auto& x) -> h5::Handle {
          using T = typename std::decay_t<decltype(x)>::value_type;
          if constexpr (std::is_same_v<T, std::string>) return h5::write_strings(g, v.name, x, "");
          else return h5::write_dataset<T>(g, v.name, {hsize_t(x.size())}, x.data(), "", "");
        },
        v.data);
    write_attributes(d, v.attrs);
    h5::set_scale(d, v.name);
    scales.emplace(v.name, std::move(d));
  }
  for (const GroupVariable& v : data.variables) {
    if (is_coordinate(v)) continue;
    const std::vector<hsize_t> shape(v.shape.begin(), v.shape.end());
    h5::Handle d = std::visit(
        [&](const auto& x) -> h5::Handle {
          using T = typename std::decay_t<decltype(x)>::value_type;
          if constexpr (std::is_same_v<T, std::string>) throw std::logic_error("write_group: strings only as coordinates");
          else return h5::write_dataset<T>(g, v.name, shape, x.data(), "", "");
        },
        v.data);
    write_attributes(d, v.attrs);
    for (unsigned k = 0; k < v.dims.size(); ++k) h5::attach(d, scales.at(v.dims[k]), k);
  }
}

void write_optimum(hid_t file, const OptimumRecord& r, const Model& model, const StepTrajectory* step) {
  const GroupData data = optimum_group(r);  // checks the record first
  h5::Handle g = h5::create_group(file, "optimum");
  write_group(g, data);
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
