// pipewalker/io/sensitivity_file.cpp — the /sensitivity group, through the one HDF5 layer
// (io/hdf5.hpp); see io/sensitivity_file.hpp and io/HDF5_LAYOUT.md.
#include "io/sensitivity_file.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/parameters.hpp"

#include "io/file_attributes.hpp"
#include "io/hdf5.hpp"
#include "io/job.hpp"

namespace pw {

const SensitivityColumn* SensitivityTable::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

void write_sensitivity_group(hid_t loc, const SensitivityTable& t) {
  h5::Handle g = h5::create_group(loc, "sensitivity");
  const std::size_t d = t.keys.size();
  h5::Handle param = h5::write_string_coordinate(g, "parameter", t.keys, "parameter key (core/parameters.hpp)");
  auto column = [&](const std::string& name, const std::vector<double>& v, const std::string& units,
                    const std::string& description) {
    if (v.size() != d) throw std::logic_error("sensitivity column " + name + " has the wrong length");
    h5::Handle ds = h5::write_dataset<double>(g, name, {hsize_t(d)}, v.data(), units, description);
    h5::set_attr<double>(ds, "_FillValue", std::nan(""));  // NaN: an index that could not be estimated
    h5::attach(ds, param, 0);
  };
  std::string bound_units = d ? t.units[0] : "1";
  for (std::size_t i = 1; i < d; ++i)
    if (t.units[i] != bound_units) bound_units.assign(1, '1');  // mixed: see units_of_bounds (assign: GCC 12 bug 105329 warns on = "1")
  column("lower", t.lower, bound_units, "lower bound of the parameter (unit: line k of units_of_bounds)");
  column("upper", t.upper, bound_units, "upper bound of the parameter (unit: line k of units_of_bounds)");
  for (const auto& c : t.columns) column(c.name, c.values, c.units, c.description);
  h5::set_attr(g, "units_of_bounds", join_lines({t.units.begin(), t.units.begin() + std::ptrdiff_t(d)}));
  write_study_header(g, t);
  h5::set_attr<std::int32_t>(g, "bootstrap", t.bootstrap);
  h5::set_attr<std::int32_t>(g, "levels", t.levels);
  h5::set_attr<double>(g, "feasible_fraction", t.feasible_fraction);
  h5::set_attr<double>(g, "output_mean", t.output_mean);
  h5::set_attr<double>(g, "output_variance", t.output_variance);
}

SensitivityTable read_sensitivity_group(const std::string& path) {
  auto f = h5::try_open_file(path);
  if (!f) throw InputError("'" + path + "' is not a readable HDF5 file");
  if (!h5::exists(*f, "sensitivity"))
    throw InputError("'" + path + "' has no /sensitivity group (not a file of `pipewalker sensitivity`)");
  try {
    h5::Handle g = h5::open_group(*f, "sensitivity");
    SensitivityTable t;
    read_study_header(g, t);
    t.bootstrap = h5::get_attr<std::int32_t>(g, "bootstrap").value_or(0);
    t.levels = h5::get_attr<std::int32_t>(g, "levels").value_or(0);
    t.feasible_fraction = h5::get_attr<double>(g, "feasible_fraction").value_or(0);
    t.output_mean = h5::get_attr<double>(g, "output_mean").value_or(0);
    t.output_variance = h5::get_attr<double>(g, "output_variance").value_or(0);
    t.keys = h5::read_strings(g, "parameter");  // checksummed words (io/hdf5.hpp), and each must be a key
    for (const std::string& k : t.keys)
      if (!find_parameter(k)) throw InputError("'" + path + "': damaged /sensitivity/parameter: '" + k + "' is not a parameter key");
    t.lower = h5::read_all<double>(g, "lower");
    t.upper = h5::read_all<double>(g, "upper");
#define PW_NAME(NAME, DESCRIPTION) #NAME,
    const char* const sobol[] = {PW_SOBOL_COLUMNS(PW_NAME)};
    const char* const morris[] = {PW_MORRIS_COLUMNS(PW_NAME)};
#undef PW_NAME
    for (const char* name : t.method == "morris" ? morris : sobol) {
      SensitivityColumn c;
      c.name = name;
      c.values = h5::read_all<double>(g, name);
      if (c.values.size() != t.keys.size()) throw InputError("'" + path + "': /sensitivity/" + c.name + " has the wrong length");
      t.columns.push_back(std::move(c));
    }
    if (t.lower.size() != t.keys.size() || t.upper.size() != t.keys.size())
      throw InputError("'" + path + "': /sensitivity bounds have the wrong length");
    return t;
  } catch (const h5::H5Error& e) {
    throw InputError("'" + path + "': damaged /sensitivity group: " + e.what());
  }
}

}  // namespace pw
