// pipewalker/io/sensitivity_file.cpp — the /sensitivity group (HDF5 C API and its HL dimension
// scales); see io/sensitivity_file.hpp and io/HDF5_LAYOUT.md.
#include "io/sensitivity_file.hpp"

#include <hdf5_hl.h>

#include <stdexcept>

#include "io/job.hpp"

namespace pw {
namespace {

struct Id {  // closes an HDF5 handle
  hid_t id;
  herr_t (*close)(hid_t);
  Id(hid_t i, herr_t (*c)(hid_t), const std::string& what) : id(i), close(c) {
    if (id < 0) throw std::runtime_error("HDF5: cannot " + what);
  }
  ~Id() { close(id); }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id; }
};

void check(herr_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("HDF5: cannot " + what);
}

void attr_string(hid_t loc, const char* name, const std::string& v) {
  Id type(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(type, v.empty() ? 1 : v.size()), "size string");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "string cset");
  Id space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
  Id a(H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, std::string("create attribute ") + name);
  check(H5Awrite(a, type, v.empty() ? "" : v.data()), std::string("write attribute ") + name);
}

template <class T>
void attr_number(hid_t loc, const char* name, T v, hid_t mem_type) {
  Id space(H5Screate(H5S_SCALAR), H5Sclose, "create scalar space");
  Id a(H5Acreate2(loc, name, mem_type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, std::string("create attribute ") + name);
  check(H5Awrite(a, mem_type, &v), std::string("write attribute ") + name);
}

hid_t column_dataset(hid_t g, const std::string& name, const std::vector<double>& v) {
  const hsize_t dims[1] = {v.size()};
  Id space(H5Screate_simple(1, dims, nullptr), H5Sclose, "create space");
  hid_t ds = H5Dcreate2(g, name.c_str(), H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (ds < 0) throw std::runtime_error("HDF5: cannot create " + name);
  if (H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    H5Dclose(ds);
    throw std::runtime_error("HDF5: cannot write " + name);
  }
  return ds;
}

void describe(hid_t ds, const std::string& units, const std::string& description) {
  attr_string(ds, "units", units);
  attr_string(ds, "description", description);
}

std::string read_attr_string(hid_t loc, const char* name) {
  if (H5Aexists(loc, name) <= 0) return {};
  Id a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, std::string("open attribute ") + name);
  Id type(H5Aget_type(a), H5Tclose, "attribute type");
  if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) > 0) return {};
  std::string s(H5Tget_size(type), '\0');
  Id mem(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(mem, s.size()), "size string");
  check(H5Aread(a, mem, s.data()), std::string("read attribute ") + name);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

template <class T>
T read_attr_number(hid_t loc, const char* name, hid_t mem_type) {
  T v{};
  if (H5Aexists(loc, name) <= 0) return v;
  Id a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose, std::string("open attribute ") + name);
  check(H5Aread(a, mem_type, &v), std::string("read attribute ") + name);
  return v;
}

}  // namespace

const SensitivityColumn* SensitivityTable::column(const std::string& name) const {
  for (const auto& c : columns)
    if (c.name == name) return &c;
  return nullptr;
}

void write_sensitivity_group(hid_t loc, const SensitivityTable& t) {
  Id g(H5Gcreate2(loc, "sensitivity", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "create group sensitivity");
  const std::size_t d = t.keys.size();
  // The coordinate: parameter keys as fixed-length UTF-8 strings, a dimension scale.
  std::size_t width = 1;
  for (const auto& k : t.keys) width = std::max(width, k.size());
  std::string packed(d * width, '\0');
  for (std::size_t i = 0; i < d; ++i) packed.replace(i * width, t.keys[i].size(), t.keys[i]);
  Id stype(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(stype, width), "size string");
  check(H5Tset_strpad(stype, H5T_STR_NULLPAD), "pad string");
  check(H5Tset_cset(stype, H5T_CSET_UTF8), "string cset");
  const hsize_t dims[1] = {d};
  Id space(H5Screate_simple(1, dims, nullptr), H5Sclose, "create space");
  Id param(H5Dcreate2(g, "parameter", stype, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, "create parameter");
  check(H5Dwrite(param, stype, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), "write parameter");
  describe(param, "1", "parameter key (core/parameters.hpp)");
  attr_string(param, "_Encoding", "utf-8");  // xarray decodes to str
  check(H5DSset_scale(param, "parameter"), "set scale parameter");

  auto column = [&](const std::string& name, const std::vector<double>& v, const std::string& units,
                    const std::string& description) {
    if (v.size() != d) throw std::runtime_error("sensitivity column " + name + " has the wrong length");
    Id ds(column_dataset(g, name, v), H5Dclose, "create " + name);
    describe(ds, units, description);
    check(H5DSattach_scale(ds, param, 0), "attach parameter to " + name);
  };
  std::string bound_units = d ? t.units[0] : "1";
  for (std::size_t i = 1; i < d; ++i)
    if (t.units[i] != bound_units) bound_units = "mixed: see units_of_bounds";
  column("lower", t.lower, bound_units, "lower bound of the parameter (its unit: units_of_bounds)");
  column("upper", t.upper, bound_units, "upper bound of the parameter (its unit: units_of_bounds)");
  for (const auto& c : t.columns) column(c.name, c.values, c.units, c.description);

  std::string unit_list;
  for (std::size_t i = 0; i < d; ++i) unit_list += (i ? "\n" : "") + t.units[i];
  attr_string(g, "units_of_bounds", unit_list);
  attr_string(g, "method", t.method);
  attr_string(g, "output", t.output);
  attr_string(g, "scramble", t.scramble);
  attr_number<std::uint64_t>(g, "n", t.n, H5T_NATIVE_UINT64);
  attr_number<std::uint64_t>(g, "seed", t.seed, H5T_NATIVE_UINT64);
  attr_number<std::uint64_t>(g, "evaluations", t.evaluations, H5T_NATIVE_UINT64);
  attr_number<std::uint64_t>(g, "used", t.used, H5T_NATIVE_UINT64);
  attr_number<std::int32_t>(g, "bootstrap", t.bootstrap, H5T_NATIVE_INT32);
  attr_number<std::int32_t>(g, "levels", t.levels, H5T_NATIVE_INT32);
  attr_number<double>(g, "confidence", t.confidence, H5T_NATIVE_DOUBLE);
  attr_number<double>(g, "feasible_fraction", t.feasible_fraction, H5T_NATIVE_DOUBLE);
  attr_number<double>(g, "output_mean", t.output_mean, H5T_NATIVE_DOUBLE);
  attr_number<double>(g, "output_variance", t.output_variance, H5T_NATIVE_DOUBLE);
}

SensitivityTable read_sensitivity_group(const std::string& path) {
  H5E_auto2_t old_func;
  void* old_data;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  struct Restore {
    H5E_auto2_t f;
    void* d;
    ~Restore() { H5Eset_auto2(H5E_DEFAULT, f, d); }
  } restore{old_func, old_data};
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw InputError("'" + path + "' is not a readable HDF5 file");
  Id f(file, H5Fclose, "open " + path);
  if (H5Lexists(f, "sensitivity", H5P_DEFAULT) <= 0)
    throw InputError("'" + path + "' has no /sensitivity group (not a file of `pipewalker sensitivity`)");
  Id g(H5Gopen2(f, "sensitivity", H5P_DEFAULT), H5Gclose, "open /sensitivity");
  SensitivityTable t;
  t.method = read_attr_string(g, "method");
  t.output = read_attr_string(g, "output");
  t.scramble = read_attr_string(g, "scramble");
  t.n = read_attr_number<std::uint64_t>(g, "n", H5T_NATIVE_UINT64);
  t.seed = read_attr_number<std::uint64_t>(g, "seed", H5T_NATIVE_UINT64);
  t.evaluations = read_attr_number<std::uint64_t>(g, "evaluations", H5T_NATIVE_UINT64);
  t.used = read_attr_number<std::uint64_t>(g, "used", H5T_NATIVE_UINT64);
  t.bootstrap = read_attr_number<std::int32_t>(g, "bootstrap", H5T_NATIVE_INT32);
  t.levels = read_attr_number<std::int32_t>(g, "levels", H5T_NATIVE_INT32);
  t.confidence = read_attr_number<double>(g, "confidence", H5T_NATIVE_DOUBLE);
  t.feasible_fraction = read_attr_number<double>(g, "feasible_fraction", H5T_NATIVE_DOUBLE);
  t.output_mean = read_attr_number<double>(g, "output_mean", H5T_NATIVE_DOUBLE);
  t.output_variance = read_attr_number<double>(g, "output_variance", H5T_NATIVE_DOUBLE);
  {
    Id param(H5Dopen2(g, "parameter", H5P_DEFAULT), H5Dclose, "open parameter");
    Id type(H5Dget_type(param), H5Tclose, "parameter type");
    Id space(H5Dget_space(param), H5Sclose, "parameter space");
    const auto d = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    const std::size_t width = H5Tget_size(type);
    std::string packed(d * width, '\0');
    check(H5Dread(param, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()), "read parameter");
    for (std::size_t i = 0; i < d; ++i) {
      std::string k = packed.substr(i * width, width);
      k.resize(k.find('\0') == std::string::npos ? k.size() : k.find('\0'));
      t.keys.push_back(k);
    }
  }
  auto read_column = [&](const char* name) {
    std::vector<double> v(t.keys.size());
    Id ds(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose, std::string("open ") + name);
    check(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), std::string("read ") + name);
    return v;
  };
  t.lower = read_column("lower");
  t.upper = read_column("upper");
#define PW_NAME(NAME, DESCRIPTION) #NAME,
  const char* const sobol[] = {PW_SOBOL_COLUMNS(PW_NAME)};
  const char* const morris[] = {PW_MORRIS_COLUMNS(PW_NAME)};
#undef PW_NAME
  for (const char* name : t.method == "morris" ? morris : sobol) {
    SensitivityColumn c;
    c.name = name;
    c.values = read_column(name);
    t.columns.push_back(std::move(c));
  }
  return t;
}

}  // namespace pw
