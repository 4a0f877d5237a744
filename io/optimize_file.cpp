#include "io/optimize_file.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "core/parameters.hpp"
#include "io/step_file.hpp"

namespace pw {
namespace {

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t a = 0;
  while (a <= s.size()) {
    std::size_t b = s.find('\n', a);
    if (b == std::string::npos) b = s.size();
    if (b > a) out.push_back(s.substr(a, b - a));
    a = b + 1;
  }
  return out;
}

std::string read_string_attribute(const H5::H5Object& object, const std::string& name) {
  H5::Attribute a = object.openAttribute(name);
  H5std_string s;
  a.read(a.getStrType(), s);
  return s;
}

std::vector<double> read_doubles(const H5::H5File& f, const std::string& path, const std::string& name,
                                 std::uint64_t expected) {
  if (!f.nameExists(name)) throw InputError(path + ": not a sweep file: dataset '" + name + "' is missing");
  H5::DataSet ds = f.openDataSet(name);
  const auto n = static_cast<std::uint64_t>(ds.getSpace().getSimpleExtentNpoints());
  if (expected != 0 && n != expected)
    throw InputError(path + ": dataset '" + name + "' has " + std::to_string(n) + " values, expected " +
                     std::to_string(expected));
  std::vector<double> v(n);
  if (n > 0) ds.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

}  // namespace

SweepBest read_sweep_best(const std::string& path, int k) {
  H5::Exception::dontPrint();
  try {
    H5::H5File f = [&] {
      try {
        return H5::H5File(path, H5F_ACC_RDONLY);
      } catch (const H5::Exception&) {
        throw InputError("--from " + path + ": cannot open as an HDF5 file");
      }
    }();
    if (f.attrExists("kind")) {
      const std::string kind = read_string_attribute(f, "kind");
      if (kind != "sweep") throw InputError(path + ": a file of kind '" + kind + "', expected a sweep file (kind 'sweep')");
    }
    if (!f.attrExists("axes")) throw InputError(path + ": not a sweep file: root attribute 'axes' is missing");
    SweepBest out;
    out.axes = split_lines(read_string_attribute(f, "axes"));
    if (out.axes.empty()) throw InputError(path + ": the sweep has no axes");
    std::vector<std::vector<double>> coords;
    std::uint64_t n = 1;
    for (const auto& key : out.axes) {
      coords.push_back(read_doubles(f, path, key, 0));
      n *= coords.back().size();
    }
    out.n_designs = n;
    const std::vector<double> V = read_doubles(f, path, "V", n);
    std::vector<double> Vx(n, std::nan(""));
    if (f.nameExists("V_exact")) Vx = read_doubles(f, path, "V_exact", n);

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
      d.axis_values.resize(coords.size());
      for (std::size_t a = coords.size(); a-- > 0;) {
        d.axis_values[a] = coords[a][rest % coords[a].size()];
        rest /= coords[a].size();
      }
      out.designs.push_back(std::move(d));
    }
    return out;
  } catch (const H5::Exception& e) {
    throw InputError(path + ": cannot read the sweep: " + e.getFuncName() + ": " + e.getDetailMsg());
  }
}

void write_optimum(H5::H5File& file, const OptimumRecord& r, const Model& model, const StepTrajectory* step) {
  const std::size_t ns = r.start_points.size(), nv = r.variables.size(), ne = r.history_V_exact.size();
  if (r.end_points.size() != ns || r.start_V_exact.size() != ns || r.end_V_exact.size() != ns ||
      r.start_evaluations.size() != ns || r.history_start.size() != ne || r.point.size() != nv || r.units.size() != nv)
    throw std::logic_error("write_optimum: inconsistent record");
  H5::Group g = file.createGroup("optimum");

  set_string_attribute(g, "method", r.method);
  set_string_attribute(g, "variables", join(r.variables, "\n"));
  set_double_attribute(g, "V_exact", r.V_exact);
  set_double_attribute(g, "V", r.V);
  set_int_attribute(g, "evaluations", r.evaluations);
  set_double_attribute(g, "seconds", r.seconds);
  const bool bound = r.binding.leg >= 0 && r.binding.condition != LimitCondition::None;
  set_int_attribute(g, "binding_leg", bound ? r.binding.leg + 1 : 0);
  set_int_attribute(g, "binding_joint", bound ? r.binding.joint : -1);
  set_int_attribute(g, "binding_condition", bound ? static_cast<int>(r.binding.condition) : 0);
  set_double_attribute(g, "binding_phase", bound ? r.binding.phase : std::nan(""));
  for (std::size_t i = 0; i < nv; ++i) set_double_attribute(g, "point." + r.variables[i], r.point[i]);
  set_string_attribute(g, "starts_from", r.starts_from);

  // Coordinates.
  std::vector<std::int32_t> starts(ns), vars(nv);
  std::iota(starts.begin(), starts.end(), 0);
  std::iota(vars.begin(), vars.end(), 0);
  std::vector<std::int64_t> evals(ne);
  std::iota(evals.begin(), evals.end(), std::int64_t{0});
  H5::DataSet c_start = write_coordinate<std::int32_t>(g, "start", starts, "1", "start number (0-based)");
  H5::DataSet c_var = write_coordinate<std::int32_t>(g, "variable", vars, "1", "optimisation variable (index into attribute 'variables')");
  set_string_attribute(c_var, "labels", join(r.variables, " "));

  const bool same_unit = std::all_of(r.units.begin(), r.units.end(), [&](const std::string& u) { return u == r.units[0]; });
  const std::string point_units = same_unit && nv > 0 ? r.units[0] : join(r.units, " ");
  std::vector<double> sp, ep;
  for (std::size_t s = 0; s < ns; ++s) {
    sp.insert(sp.end(), r.start_points[s].begin(), r.start_points[s].end());
    ep.insert(ep.end(), r.end_points[s].begin(), r.end_points[s].end());
  }
  const hsize_t hs = ns, hv = nv, he = ne;
  H5::DataSet d = write_dataset<double>(g, "start_points", {hs, hv}, sp.data(), point_units,
                                        "start of each refinement (as given), per variable");
  attach_scales(d, {&c_start, &c_var});
  d = write_dataset<double>(g, "end_points", {hs, hv}, ep.data(), point_units,
                            "best feasible point of each refinement; NaN where the start was refused");
  attach_scales(d, {&c_start, &c_var});
  d = write_dataset<double>(g, "start_V_exact", {hs}, r.start_V_exact.data(), "m/s",
                            "V_exact at each start (moved into the gait constraints if needed); NaN if refused");
  attach_scale(d, c_start, 0);
  d = write_dataset<double>(g, "end_V_exact", {hs}, r.end_V_exact.data(), "m/s",
                            "V_exact at each refinement's end point; NaN if refused");
  attach_scale(d, c_start, 0);
  d = write_dataset<std::int64_t>(g, "start_evaluations", {hs}, r.start_evaluations.data(), "1",
                                  "objective evaluations of each refinement");
  attach_scale(d, c_start, 0);
  if (ne > 0) {
    H5::DataSet c_eval = write_coordinate<std::int64_t>(g, "evaluation", evals, "1", "objective evaluation, all starts in order");
    d = write_dataset<double>(g, "history_V_exact", {he}, r.history_V_exact.data(), "m/s",
                              "V_exact at each evaluation; NaN where the point broke the gait constraints");
    attach_scale(d, c_eval, 0);
    d = write_dataset<std::int64_t>(g, "history_start", {he}, r.history_start.data(), "1",
                                    "the start (0-based) each evaluation belongs to");
    attach_scale(d, c_eval, 0);
  }
  if (step) {
    H5::Group sg = g.createGroup("step");
    write_step(sg, model, *step);
  }
}

void write_optimize_file(const std::string& path, bool force, const Job& job, const OptimumRecord& record,
                         const Model& model, const StepTrajectory* step) {
  write_file_atomically(path, force, [&](H5::H5File& file) {
    write_common_attributes(file, "optimize", job);
    write_optimum(file, record, model, step);
  });
}

}  // namespace pw
