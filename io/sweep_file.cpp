#include "io/sweep_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <H5DSpublic.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include "core/model.hpp"
#include "core/parameters.hpp"
#include "io/step_file.hpp"

namespace pw {

// ---- columns and stacked steps ---------------------------------------------------------------

void SweepColumns::resize(std::size_t n) {
  V.resize(n);
  V_exact.resize(n);
  binding_phase.resize(n);
  feasible.resize(n);
  status.resize(n);
  binding_leg.resize(n);
  binding_joint.resize(n);
  binding_condition.resize(n);
}

namespace {
constexpr std::size_t kJointVals = kLegs * 2;  // per sample: [8][2]
constexpr std::size_t kReactVals = kLegs * 3;  // per sample: [8][3]

template <class T>
void append_range(std::vector<T>& to, const std::vector<T>& from, std::size_t begin, std::size_t n) {
  to.insert(to.end(), from.begin() + std::ptrdiff_t(begin), from.begin() + std::ptrdiff_t(begin + n));
}
}  // namespace

void StackedSteps::append(std::uint64_t linear, const StepTrajectory& step) {
  if (design.empty()) n_samples = step.n_samples;
  if (step.n_samples != n_samples) throw std::runtime_error("steps of different sample counts cannot be stacked");
  const std::size_t n = std::size_t(n_samples);
  design.push_back(linear);
  speed.push_back(step.speed);
  append_range(t, step.t, 0, n);
  append_range(q, step.q, 0, n * kJointVals);
  append_range(qdot, step.qdot, 0, n * kJointVals);
  append_range(qddot, step.qddot, 0, n * kJointVals);
  append_range(torque, step.torque, 0, n * kJointVals);
  append_range(foot, step.foot, 0, n * kJointVals);
  append_range(reaction, step.reaction, 0, n * kReactVals);
  append_range(supporting, step.supporting, 0, n * kLegs);
}

void StackedSteps::append(const StackedSteps& o, std::size_t i) {
  if (design.empty()) n_samples = o.n_samples;
  if (o.n_samples != n_samples) throw std::runtime_error("steps of different sample counts cannot be stacked");
  const std::size_t n = std::size_t(n_samples);
  design.push_back(o.design[i]);
  speed.push_back(o.speed[i]);
  append_range(t, o.t, i * n, n);
  append_range(q, o.q, i * n * kJointVals, n * kJointVals);
  append_range(qdot, o.qdot, i * n * kJointVals, n * kJointVals);
  append_range(qddot, o.qddot, i * n * kJointVals, n * kJointVals);
  append_range(torque, o.torque, i * n * kJointVals, n * kJointVals);
  append_range(foot, o.foot, i * n * kJointVals, n * kJointVals);
  append_range(reaction, o.reaction, i * n * kReactVals, n * kReactVals);
  append_range(supporting, o.supporting, i * n * kLegs, n * kLegs);
}

void StackedSteps::clear() {
  design.clear();
  speed.clear();
  t.clear();
  q.clear();
  qdot.clear();
  qddot.clear();
  torque.clear();
  foot.clear();
  reaction.clear();
  supporting.clear();
}

std::string fingerprint_hex(std::uint64_t f) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f));
  return buf;
}

namespace {

// ---- HDF5 helpers ----------------------------------------------------------------------------

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t), const char* what) : id_(id), closer_(closer) {
    if (id < 0) throw std::runtime_error(std::string("HDF5: cannot ") + what);
  }
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      closer_ = o.closer_;
      o.id_ = -1;
    }
    return *this;
  }
  void reset() {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = -1;
  }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = -1;
  herr_t (*closer_)(hid_t) = nullptr;
};

void check(herr_t r, const std::string& what) {
  if (r < 0) throw std::runtime_error("HDF5: cannot " + what);
}

// Silences HDF5's error printing while probing files that may be incomplete.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }

 private:
  H5E_auto2_t func_ = nullptr;
  void* data_ = nullptr;
};

template <class T> hid_t mem_type();
template <> hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> hid_t mem_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }
template <> hid_t mem_type<std::int8_t>() { return H5T_NATIVE_INT8; }
template <> hid_t mem_type<std::int32_t>() { return H5T_NATIVE_INT32; }
template <> hid_t mem_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> hid_t mem_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <class T> hid_t file_type();
template <> hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> hid_t file_type<std::uint8_t>() { return H5T_STD_U8LE; }
template <> hid_t file_type<std::int8_t>() { return H5T_STD_I8LE; }
template <> hid_t file_type<std::int32_t>() { return H5T_STD_I32LE; }
template <> hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> hid_t file_type<std::uint64_t>() { return H5T_STD_U64LE; }

Handle string_type() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(t, H5T_VARIABLE), "set string size");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "set string charset");
  return t;
}

void attr_string(hid_t obj, const std::string& name, const std::string& value) {
  Handle t = string_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "delete attribute " + name);
  Handle a(H5Acreate2(obj, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "create attribute");
  const char* p = value.c_str();
  check(H5Awrite(a, t, &p), "write attribute " + name);
}

template <class T>
void attr_scalar(hid_t obj, const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "create dataspace");
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "delete attribute " + name);
  Handle a(H5Acreate2(obj, name.c_str(), file_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           "create attribute");
  check(H5Awrite(a, mem_type<T>(), &value), "write attribute " + name);
}

template <class T>
void attr_array(hid_t obj, const std::string& name, const std::vector<T>& values) {
  hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create dataspace");
  Handle a(H5Acreate2(obj, name.c_str(), file_type<T>(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
           "create attribute");
  check(H5Awrite(a, mem_type<T>(), values.data()), "write attribute " + name);
}

std::optional<std::string> read_attr_string(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, "open attribute");
  Handle ft(H5Aget_type(a), H5Tclose, "get attribute type");
  if (H5Tget_class(ft) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(ft) > 0) {
    Handle t = string_type();
    char* p = nullptr;
    if (H5Aread(a, t, &p) < 0) return std::nullopt;
    std::string s = p ? p : "";
    Handle space(H5Aget_space(a), H5Sclose, "get space");
    H5Dvlen_reclaim(t, space, H5P_DEFAULT, &p);
    return s;
  }
  std::size_t n = H5Tget_size(ft);
  std::string s(n, '\0');
  Handle t(H5Tcopy(ft), H5Tclose, "copy type");
  if (H5Aread(a, t, s.data()) < 0) return std::nullopt;
  s.resize(std::strlen(s.c_str()));
  return s;
}

template <class T>
std::optional<T> read_attr_scalar(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return std::nullopt;
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, "open attribute");
  T v{};
  if (H5Aread(a, mem_type<T>(), &v) < 0) return std::nullopt;
  return v;
}

void units_and_description(hid_t ds, const std::string& units, const std::string& description) {
  attr_string(ds, "units", units);
  attr_string(ds, "description", description);
}

// A dataset of `dims`; chunked (and gzip'd when `gzip`) if `chunk` is non-empty.
template <class T>
Handle create_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                      const std::vector<hsize_t>& chunk = {}, bool gzip = false) {
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), nullptr), H5Sclose, "create dataspace");
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "create property list");
  if (!chunk.empty()) {
    check(H5Pset_chunk(dcpl, int(chunk.size()), chunk.data()), "set chunk");
    if (gzip) {
      check(H5Pset_shuffle(dcpl), "set shuffle");
      check(H5Pset_deflate(dcpl, 1), "set deflate");
    }
  }
  // Every element gets written: no fill pass (it would double the I/O of large grids).
  check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "set fill time");
  return Handle(H5Dcreate2(loc, name.c_str(), file_type<T>(), space, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose,
                ("create dataset " + name).c_str());
}

template <class T>
void write_all(hid_t ds, const T* data) {
  check(H5Dwrite(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset");
}

// A 1-d string dataset, e.g. a coordinate of keys: fixed-length UTF-8 (NUL-padded to the longest
// value), so the bytes are the content and a file compares byte for byte; attribute `_Encoding`
// ("utf-8") makes xarray decode the values to str.
Handle create_string_dataset(hid_t loc, const std::string& name, const std::vector<std::string>& values) {
  hsize_t n = values.size();
  std::size_t width = 1;
  for (const auto& v : values) width = std::max(width, v.size());
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose, "copy string type");
  check(H5Tset_size(t, width), "set string size");
  check(H5Tset_strpad(t, H5T_STR_NULLPAD), "set string padding");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "set string charset");
  Handle space(H5Screate_simple(1, &n, nullptr), H5Sclose, "create dataspace");
  Handle ds(H5Dcreate2(loc, name.c_str(), t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
            ("create dataset " + name).c_str());
  std::string buf(std::size_t(n) * width, '\0');
  for (std::size_t i = 0; i < values.size(); ++i) std::memcpy(buf.data() + i * width, values[i].data(), values[i].size());
  if (n > 0) check(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "write dataset " + name);
  attr_string(ds, "_Encoding", "utf-8");
  return ds;
}

// Writes/reads a box [start, start + count) of ds from/into contiguous memory.
template <class T>
void io_box(hid_t ds, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, T* data, bool write) {
  Handle fspace(H5Dget_space(ds), H5Sclose, "get dataspace");
  check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select");
  hsize_t n = 1;
  for (auto c : count) n *= c;
  if (n == 0) return;
  Handle mspace(H5Screate_simple(1, &n, nullptr), H5Sclose, "create dataspace");
  if (write)
    check(H5Dwrite(ds, mem_type<T>(), mspace, fspace, H5P_DEFAULT, data), "write dataset");
  else
    check(H5Dread(ds, mem_type<T>(), mspace, fspace, H5P_DEFAULT, data), "read dataset");
}

// The linear range [b, e) of a C-order array of `shape` as at most 2d-1 boxes, in order.
struct Box {
  std::vector<hsize_t> start, count;
  hsize_t size() const {
    hsize_t n = 1;
    for (auto c : count) n *= c;
    return n;
  }
};
void boxes_of_range(const std::vector<hsize_t>& shape, std::size_t k, std::vector<hsize_t>& prefix,
                    hsize_t b, hsize_t e, std::vector<Box>& out) {
  if (b >= e) return;
  const std::size_t d = shape.size();
  auto box = [&](hsize_t s, hsize_t c) {
    Box x;
    x.start = prefix;
    x.count.assign(prefix.size(), 1);
    x.start.push_back(s);
    x.count.push_back(c);
    for (std::size_t j = k + 1; j < d; ++j) {
      x.start.push_back(0);
      x.count.push_back(shape[j]);
    }
    out.push_back(std::move(x));
  };
  if (k + 1 == d) {
    box(b, e - b);
    return;
  }
  hsize_t stride = 1;
  for (std::size_t j = k + 1; j < d; ++j) stride *= shape[j];
  hsize_t ib = b / stride, rb = b % stride, ie = e / stride, re = e % stride;
  if (ib == ie) {
    prefix.push_back(ib);
    boxes_of_range(shape, k + 1, prefix, rb, re, out);
    prefix.pop_back();
    return;
  }
  if (rb != 0) {
    prefix.push_back(ib);
    boxes_of_range(shape, k + 1, prefix, rb, stride, out);
    prefix.pop_back();
    ++ib;
  }
  if (ie > ib) box(ib, ie - ib);
  if (re != 0) {
    prefix.push_back(ie);
    boxes_of_range(shape, k + 1, prefix, 0, re, out);
    prefix.pop_back();
  }
}

template <class T>
void io_linear(hid_t ds, const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, T* data, bool write) {
  std::vector<Box> boxes;
  std::vector<hsize_t> prefix;
  boxes_of_range(shape, 0, prefix, begin, begin + n, boxes);
  hsize_t off = 0;
  for (const auto& b : boxes) {
    io_box(ds, b.start, b.count, data + off, write);
    off += b.size();
  }
}

template <class T>
std::vector<T> read_all(hid_t loc, const char* name) {
  Handle ds(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose, (std::string("open dataset ") + name).c_str());
  Handle space(H5Dget_space(ds), H5Sclose, "get dataspace");
  hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n < 0) throw std::runtime_error(std::string("HDF5: cannot size dataset ") + name);
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0) check(H5Dread(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), std::string("read ") + name);
  return v;
}

std::uint64_t dataset_length(hid_t loc, const char* name) {
  Handle ds(H5Dopen2(loc, name, H5P_DEFAULT), H5Dclose, (std::string("open dataset ") + name).c_str());
  Handle space(H5Dget_space(ds), H5Sclose, "get dataspace");
  return std::uint64_t(H5Sget_simple_extent_npoints(space));
}

template <class T>
void flags(hid_t ds, const std::vector<T>& values, const std::string& meanings) {
  attr_array(ds, "flag_values", values);
  attr_string(ds, "flag_meanings", meanings);
}

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::size_t p = 0;
  while (p <= s.size()) {
    auto q = s.find('\n', p);
    if (q == std::string::npos) q = s.size();
    out.push_back(s.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

std::vector<std::string> axis_keys(const SweepMeta& m) {
  std::vector<std::string> keys;
  for (const auto& a : m.axes) keys.push_back(a.key);
  return keys;
}

void meta_attributes(hid_t root, const SweepMeta& m) {
  attr_string(root, "axes", join_lines(axis_keys(m)));
  attr_scalar<std::uint64_t>(root, "n_designs", m.n_designs);
  attr_string(root, "mode", m.mode);
  attr_string(root, "trajectories", m.trajectories);
}

void timing_attributes(hid_t root, const SweepTiming& t) {
  attr_scalar<std::int32_t>(root, "threads", t.threads);
  attr_scalar<double>(root, "run_seconds", t.run_seconds);
  attr_scalar<double>(root, "compute_seconds", t.compute_seconds);
  attr_scalar<double>(root, "write_seconds", t.write_seconds);
  attr_scalar<double>(root, "designs_per_second", t.designs_per_second);
}

std::pair<std::string, std::string> unit_of(const std::string& key) {
  if (const ParameterSpec* p = find_parameter(key)) return {std::string(p->unit), std::string(p->description)};
  return {"1", key};
}

// Axis coordinates as dimension scales; returns their handles in order.
std::vector<Handle> write_axis_scales(hid_t loc, const SweepMeta& m) {
  std::vector<Handle> scales;
  for (const auto& a : m.axes) {
    Handle ds = create_dataset<double>(loc, a.key, {hsize_t(a.values.size())});
    write_all(ds, a.values.data());
    auto [u, d] = unit_of(a.key);
    units_and_description(ds, u, d);
    check(H5DSset_scale(ds, a.key.c_str()), "set scale " + a.key);
    scales.push_back(std::move(ds));
  }
  return scales;
}

// The per-design datasets, in one place so the final, shard and chunk files agree.
struct FieldSet {
  Handle V, V_exact, feasible, status, binding_leg, binding_joint, binding_condition, binding_phase;

  // dims: the grid shape (final file) or one flat dimension (shard, chunk files).
  void create(hid_t loc, const std::vector<hsize_t>& dims, bool describe) {
    V = create_dataset<double>(loc, "V", dims);
    V_exact = create_dataset<double>(loc, "V_exact", dims);
    feasible = create_dataset<std::uint8_t>(loc, "feasible", dims);
    status = create_dataset<std::int8_t>(loc, "status", dims);
    binding_leg = create_dataset<std::int8_t>(loc, "binding_leg", dims);
    binding_joint = create_dataset<std::int8_t>(loc, "binding_joint", dims);
    binding_condition = create_dataset<std::int8_t>(loc, "binding_condition", dims);
    binding_phase = create_dataset<double>(loc, "binding_phase", dims);
    if (!describe) return;
    units_and_description(V, "m/s", "maximum admissible speed V (multiple of solver.dv); NaN where infeasible");
    units_and_description(V_exact, "m/s", "first speed at which a drive limit breaks; NaN where infeasible or in scan mode");
    units_and_description(feasible, "1", "1 where the gait is feasible");
    flags<std::uint8_t>(feasible, {0, 1}, "infeasible feasible");
    units_and_description(status, "1", "speed status");
    flags<std::int8_t>(status, {0, 1, 2, 3}, "feasible infeasible at_rest capped");
    units_and_description(binding_leg, "1", "leg (1..8) of the binding limit, 0 none");
    flags<std::int8_t>(binding_leg, {0, 1, 2, 3, 4, 5, 6, 7, 8}, "none leg_1 leg_2 leg_3 leg_4 leg_5 leg_6 leg_7 leg_8");
    units_and_description(binding_joint, "1", "joint of the binding limit: 0 hip, 1 knee, -1 none");
    flags<std::int8_t>(binding_joint, {-1, 0, 1}, "none hip knee");
    units_and_description(binding_condition, "1", "drive envelope condition that binds");
    flags<std::int8_t>(binding_condition, {0, 1, 2, 3, 4}, "none speed_limit current_limit motor_line braking_limit");
    units_and_description(binding_phase, "1", "phase t/T at which the binding limit binds; NaN none");
  }
  void open(hid_t loc) {
    V = Handle(H5Dopen2(loc, "V", H5P_DEFAULT), H5Dclose, "open V");
    V_exact = Handle(H5Dopen2(loc, "V_exact", H5P_DEFAULT), H5Dclose, "open V_exact");
    feasible = Handle(H5Dopen2(loc, "feasible", H5P_DEFAULT), H5Dclose, "open feasible");
    status = Handle(H5Dopen2(loc, "status", H5P_DEFAULT), H5Dclose, "open status");
    binding_leg = Handle(H5Dopen2(loc, "binding_leg", H5P_DEFAULT), H5Dclose, "open binding_leg");
    binding_joint = Handle(H5Dopen2(loc, "binding_joint", H5P_DEFAULT), H5Dclose, "open binding_joint");
    binding_condition = Handle(H5Dopen2(loc, "binding_condition", H5P_DEFAULT), H5Dclose, "open binding_condition");
    binding_phase = Handle(H5Dopen2(loc, "binding_phase", H5P_DEFAULT), H5Dclose, "open binding_phase");
  }
  void attach(const std::vector<Handle>& scales) {
    for (hid_t ds : {hid_t(V), hid_t(V_exact), hid_t(feasible), hid_t(status), hid_t(binding_leg),
                     hid_t(binding_joint), hid_t(binding_condition), hid_t(binding_phase)})
      for (std::size_t k = 0; k < scales.size(); ++k)
        check(H5DSattach_scale(ds, scales[k], unsigned(k)), "attach scale");
  }
  // Field by field: one dataset's range at a time.
  void io(const std::vector<hsize_t>& shape, hsize_t begin, SweepColumns& c, bool write) {
    const hsize_t n = c.size();
    io_linear(V, shape, begin, n, c.V.data(), write);
    io_linear(V_exact, shape, begin, n, c.V_exact.data(), write);
    io_linear(feasible, shape, begin, n, c.feasible.data(), write);
    io_linear(status, shape, begin, n, c.status.data(), write);
    io_linear(binding_leg, shape, begin, n, c.binding_leg.data(), write);
    io_linear(binding_joint, shape, begin, n, c.binding_joint.data(), write);
    io_linear(binding_condition, shape, begin, n, c.binding_condition.data(), write);
    io_linear(binding_phase, shape, begin, n, c.binding_phase.data(), write);
  }
};

// /trajectories: stacked steps, one design per HDF5 chunk, gzip'd.
class StepsWriter {
 public:
  // shape and keys: of the grid, for grid_index.
  StepsWriter(hid_t file, const std::vector<hsize_t>& shape, const std::vector<std::string>& keys,
              const std::string& mode, std::uint64_t count, int n_samples, bool compress = true,
              std::function<Design(std::uint64_t)> design_of = {})
      : ns_(hsize_t(n_samples)), shape_(shape), design_of_(std::move(design_of)) {
    group_ = Handle(H5Gcreate2(file, "trajectories", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                    "create group trajectories");
    attr_string(group_, "description", mode == "best"
                                           ? "steps at speed V of the designs of highest V (V descending)"
                                           : "steps at speed V of every design with a step (V > 0)");
    const hsize_t K = count, d = shape_.size();
    auto small = [&](const char* name, std::vector<std::int32_t> v, const char* desc) {
      Handle ds = create_dataset<std::int32_t>(group_, name, {hsize_t(v.size())});
      write_all(ds, v.data());
      units_and_description(ds, "1", desc);
      check(H5DSset_scale(ds, name), std::string("set scale ") + name);
      return ds;
    };
    const bool z = K > 0 && compress;  // chunk files: contiguous, uncompressed
    auto chunk_k = [&]() { return z ? std::vector<hsize_t>{std::min<hsize_t>(K, 4096)} : std::vector<hsize_t>{}; };
    design_ = create_dataset<std::int64_t>(group_, "design", {K}, chunk_k());
    units_and_description(design_, "1", "linear grid index of the stored design");
    check(H5DSset_scale(design_, "design"), "set scale design");
    std::vector<std::int32_t> seq(ns_);
    for (hsize_t i = 0; i < ns_; ++i) seq[i] = std::int32_t(i);
    Handle sample = small("sample", seq, "sample n = 0..samples");
    Handle leg = small("leg", {1, 2, 3, 4, 5, 6, 7, 8}, "leg 1..8");
    Handle joint = small("joint", {0, 1}, "joint: 0 hip (q1), 1 knee (q2)");
    attr_string(joint, "labels", "hip knee");
    Handle axis = small("axis", {0, 1}, "leg-frame axis: 0 x_i, 1 y_i");
    attr_string(axis, "labels", "x y");
    Handle component = small("component", {0, 1, 2}, "reaction component: 0 F (along x_i), 1 N (along y_i), 2 Phi (along z_i)");
    attr_string(component, "labels", "F N Phi");
    std::vector<std::int32_t> ax(d);
    for (hsize_t i = 0; i < d; ++i) ax[i] = std::int32_t(i);
    Handle axis_dim = small("axis_dim", ax, "sweep axis (see the labels attribute)");
    attr_string(axis_dim, "labels", join_lines(keys));
    auto chunk1 = [&](std::vector<hsize_t> dims) {
      std::vector<hsize_t> c = dims;
      c[0] = 1;
      return c;
    };
    grid_index_ = create_dataset<std::int64_t>(group_, "grid_index", {K, d},
                                               z ? std::vector<hsize_t>{std::min<hsize_t>(K, 4096), d} : std::vector<hsize_t>{});
    units_and_description(grid_index_, "1", "multi-index of the design in the grid (one entry per axis)");
    speed_ = create_dataset<double>(group_, "speed", {K}, chunk_k());
    units_and_description(speed_, "m/s", "speed v of the step (the design's V)");
    auto mk = [&](std::vector<hsize_t> dims, const char* name) {
      return create_dataset<double>(group_, name, dims, z ? chunk1(dims) : std::vector<hsize_t>{}, z);
    };
    t_ = mk({K, ns_}, "t");
    units_and_description(t_, "s", "time t = n T / samples");
    q_ = mk({K, ns_, 8, 2}, "q");
    units_and_description(q_, "rad", "joint angles");
    qdot_ = mk({K, ns_, 8, 2}, "qdot");
    units_and_description(qdot_, "rad/s", "joint rates");
    qddot_ = mk({K, ns_, 8, 2}, "qddot");
    units_and_description(qddot_, "rad/s^2", "joint accelerations");
    torque_ = mk({K, ns_, 8, 2}, "torque");
    units_and_description(torque_, "N m", "drive torques M1, M2");
    foot_ = mk({K, ns_, 8, 2}, "foot");
    units_and_description(foot_, "m", "foot (x_i, y_i) in the leg frame");
    reaction_ = mk({K, ns_, 8, 3}, "reaction");
    units_and_description(reaction_, "N", "wall force (F, N, Phi) on the foot, leg frame");
    supporting_ = create_dataset<std::uint8_t>(group_, "supporting", {K, ns_, 8},
                                               z ? std::vector<hsize_t>{1, ns_, 8} : std::vector<hsize_t>{}, z);
    units_and_description(supporting_, "1", "1 while the leg carries load");
    flags<std::uint8_t>(supporting_, {0, 1}, "swing support");

    for (hid_t ds : {hid_t(grid_index_), hid_t(speed_), hid_t(t_), hid_t(q_), hid_t(qdot_), hid_t(qddot_),
                     hid_t(torque_), hid_t(foot_), hid_t(reaction_), hid_t(supporting_)})
      check(H5DSattach_scale(ds, design_, 0), "attach design");
    check(H5DSattach_scale(grid_index_, axis_dim, 1), "attach axis_dim");
    for (hid_t ds : {hid_t(t_), hid_t(q_), hid_t(qdot_), hid_t(qddot_), hid_t(torque_), hid_t(foot_),
                     hid_t(reaction_), hid_t(supporting_)})
      check(H5DSattach_scale(ds, sample, 1), "attach sample");
    for (hid_t ds : {hid_t(q_), hid_t(qdot_), hid_t(qddot_), hid_t(torque_), hid_t(foot_), hid_t(reaction_),
                     hid_t(supporting_)})
      check(H5DSattach_scale(ds, leg, 2), "attach leg");
    for (hid_t ds : {hid_t(q_), hid_t(qdot_), hid_t(qddot_), hid_t(torque_)})
      check(H5DSattach_scale(ds, joint, 3), "attach joint");
    check(H5DSattach_scale(foot_, axis, 3), "attach axis");
    check(H5DSattach_scale(reaction_, component, 3), "attach component");
    if (design_of_) {
      // Per-design values, from the design each step was computed for: every row of the
      // parameter table (NaN: derived, not set) and the values make_model derives.
      std::vector<std::string> param_keys, units;
      for (const ParameterSpec& p : parameter_table()) {
        param_keys.emplace_back(p.key);
        units.emplace_back(p.unit);
      }
      n_params_ = param_keys.size();
      Handle parameter = create_string_dataset(group_, "parameter", param_keys);
      units_and_description(parameter, "1", "parameter key (core/parameters.hpp), one per column of design_values");
      check(H5DSset_scale(parameter, "parameter"), "set scale parameter");
      Handle derived = create_string_dataset(group_, "derived", {"h", "lift", "a2", "b2", "I2"});
      units_and_description(derived, "1", "derived value: clearance h, swing height Delta (lift), link 2 a2, b2, I2");
      check(H5DSset_scale(derived, "derived"), "set scale derived");
      const hsize_t P = n_params_, D = kDerived;
      design_values_ = create_dataset<double>(group_, "design_values", {K, P},
                                              z ? std::vector<hsize_t>{std::min<hsize_t>(K, 4096), P} : std::vector<hsize_t>{});
      units_and_description(design_values_, "various",
                            "value of each parameter key for the stored design (the unit of column k is "
                            "line k of parameter_units); NaN: derived, not set");
      attr_string(design_values_, "parameter_units", join_lines(units));
      derived_values_ = create_dataset<double>(group_, "derived_values", {K, D},
                                               z ? std::vector<hsize_t>{std::min<hsize_t>(K, 4096), D} : std::vector<hsize_t>{});
      units_and_description(derived_values_, "various",
                            "values derived for the stored design by make_model: h = rho - d, lift Delta, "
                            "a2, b2, I2 (units: line k of derived_units)");
      attr_string(derived_values_, "derived_units", "m\nm\nm\nm\nkg m^2");
      check(H5DSattach_scale(design_values_, design_, 0), "attach design");
      check(H5DSattach_scale(design_values_, parameter, 1), "attach parameter");
      check(H5DSattach_scale(derived_values_, design_, 0), "attach design");
      check(H5DSattach_scale(derived_values_, derived, 1), "attach derived");
    }
    count_ = K;
  }

  void append(const StackedSteps& s) {
    const hsize_t k = s.count();
    if (k == 0) return;
    if (next_ + k > count_) throw std::runtime_error("more trajectories than announced");
    if (hsize_t(s.n_samples) != ns_) throw std::runtime_error("trajectory sample count mismatch");
    const hsize_t d = shape_.size();
    std::vector<std::int64_t> design(k), gi(k * d);
    for (hsize_t i = 0; i < k; ++i) {
      design[i] = std::int64_t(s.design[i]);
      std::uint64_t l = s.design[i];
      for (hsize_t j = d; j-- > 0;) {
        gi[i * d + j] = std::int64_t(l % shape_[j]);
        l /= shape_[j];
      }
    }
    io_box(design_, {next_}, {k}, design.data(), true);
    io_box(grid_index_, {next_, 0}, {k, d}, gi.data(), true);
    io_box(speed_, {next_}, {k}, const_cast<double*>(s.speed.data()), true);
    auto w = [&](hid_t ds, const auto& v, std::vector<hsize_t> tail) {
      std::vector<hsize_t> start(tail.size() + 1, 0), count{k};
      start[0] = next_;
      count.insert(count.end(), tail.begin(), tail.end());
      using T = typename std::decay_t<decltype(v)>::value_type;
      io_box(ds, start, count, const_cast<T*>(v.data()), true);
    };
    w(t_, s.t, {ns_});
    w(q_, s.q, {ns_, 8, 2});
    w(qdot_, s.qdot, {ns_, 8, 2});
    w(qddot_, s.qddot, {ns_, 8, 2});
    w(torque_, s.torque, {ns_, 8, 2});
    w(foot_, s.foot, {ns_, 8, 2});
    w(reaction_, s.reaction, {ns_, 8, 3});
    w(supporting_, s.supporting, {ns_, 8});
    if (design_of_) {
      const auto table = parameter_table();
      std::vector<double> values(k * n_params_), derived(k * kDerived);
      for (hsize_t i = 0; i < k; ++i) {
        const Design evaluated = design_of_(s.design[i]);
        for (std::size_t p = 0; p < n_params_; ++p) values[i * n_params_ + p] = table[p].get(evaluated);
        const Model m = make_model(evaluated);
        const double dv[kDerived] = {m.h, m.lift, m.a2, m.b2, m.I2};
        std::copy(dv, dv + kDerived, derived.begin() + std::ptrdiff_t(i * kDerived));
      }
      io_box(design_values_, {next_, 0}, {k, hsize_t(n_params_)}, values.data(), true);
      io_box(derived_values_, {next_, 0}, {k, hsize_t(kDerived)}, derived.data(), true);
    }
    next_ += k;
  }

  void finish() {
    if (next_ != count_) throw std::runtime_error("fewer trajectories written than announced");
  }

 private:
  hsize_t ns_;
  std::vector<hsize_t> shape_;
  static constexpr std::size_t kDerived = 5;  // h, lift, a2, b2, I2
  hsize_t count_ = 0, next_ = 0;
  std::function<Design(std::uint64_t)> design_of_;
  std::size_t n_params_ = 0;
  Handle design_values_, derived_values_;
  Handle group_, design_, grid_index_, speed_, t_, q_, qdot_, qddot_, torque_, foot_, reaction_, supporting_;
};

// Reads stored steps with index in [lo, hi) of a /trajectories group (design sorted ascending).
void read_steps_group(hid_t file, const std::vector<std::int64_t>& design, std::uint64_t lo, std::uint64_t hi,
                      StackedSteps& out) {
  auto b = std::lower_bound(design.begin(), design.end(), std::int64_t(lo));
  auto e = std::lower_bound(design.begin(), design.end(), std::int64_t(hi));
  const hsize_t i0 = hsize_t(b - design.begin()), k = hsize_t(e - b);
  if (k == 0) return;
  Handle g(H5Gopen2(file, "trajectories", H5P_DEFAULT), H5Gclose, "open trajectories");
  Handle tds(H5Dopen2(g, "t", H5P_DEFAULT), H5Dclose, "open t");
  Handle tsp(H5Dget_space(tds), H5Sclose, "get space");
  hsize_t dims[2];
  H5Sget_simple_extent_dims(tsp, dims, nullptr);
  const hsize_t ns = dims[1];
  if (out.count() == 0) out.n_samples = int(ns);
  if (hsize_t(out.n_samples) != ns) throw std::runtime_error("trajectory sample count mismatch");
  auto r = [&](const char* name, auto& vec, std::vector<hsize_t> tail) {
    Handle ds(H5Dopen2(g, name, H5P_DEFAULT), H5Dclose, (std::string("open ") + name).c_str());
    std::vector<hsize_t> start(tail.size() + 1, 0), count{k};
    start[0] = i0;
    count.insert(count.end(), tail.begin(), tail.end());
    hsize_t n = 1;
    for (auto c : count) n *= c;
    const std::size_t old = vec.size();
    vec.resize(old + n);
    io_box(ds, start, count, vec.data() + old, false);
  };
  for (hsize_t i = 0; i < k; ++i) out.design.push_back(std::uint64_t(design[i0 + i]));
  r("speed", out.speed, {});
  r("t", out.t, {ns});
  r("q", out.q, {ns, 8, 2});
  r("qdot", out.qdot, {ns, 8, 2});
  r("qddot", out.qddot, {ns, 8, 2});
  r("torque", out.torque, {ns, 8, 2});
  r("foot", out.foot, {ns, 8, 2});
  r("reaction", out.reaction, {ns, 8, 3});
  r("supporting", out.supporting, {ns, 8});
}

std::vector<std::int64_t> read_design_index(hid_t file) {
  if (H5Lexists(file, "trajectories", H5P_DEFAULT) <= 0) return {};
  Handle g(H5Gopen2(file, "trajectories", H5P_DEFAULT), H5Gclose, "open trajectories");
  return read_all<std::int64_t>(g, "design");
}

Handle open_file(const std::string& path) {
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, ("open " + path).c_str());
}

}  // namespace

// ---- chunk files -----------------------------------------------------------------------------

void write_chunk_file(const std::string& path, const ChunkHeader& h, const SweepColumns& columns,
                      const StackedSteps* steps) {
  const std::string tmp = path + ".tmp";
  {
    Handle f(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose, ("create " + tmp).c_str());
    attr_string(f, "kind", "sweep_chunk");
    attr_string(f, "job_fingerprint", fingerprint_hex(h.fingerprint));
    attr_scalar<std::uint64_t>(f, "chunk", h.chunk);
    attr_scalar<std::uint64_t>(f, "begin", h.begin);
    attr_scalar<std::uint64_t>(f, "end", h.end);
    attr_scalar<std::uint64_t>(f, "n_steps", steps ? steps->count() : 0);
    attr_scalar<double>(f, "compute_seconds", h.compute_seconds);
    FieldSet fs;
    fs.create(f, {hsize_t(columns.size())}, false);
    fs.io({hsize_t(columns.size())}, 0, const_cast<SweepColumns&>(columns), true);
    if (steps && steps->count() > 0) {
      // flat: grid_index over one axis of linear indices (unused on read)
      StepsWriter sw(f, {hsize_t(1) << 62}, {"design"}, "all", steps->count(), steps->n_samples, false);
      sw.append(*steps);
      sw.finish();
    }
    attr_string(f, "complete", "yes");  // last: a file without it is not a chunk
  }
  commit_file(tmp, path);
}

std::optional<ChunkHeader> read_chunk_header(const std::string& path) {
  QuietErrors quiet;
  try {
    hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (id < 0) return std::nullopt;
    Handle f(id, H5Fclose, "open");
    if (read_attr_string(f, "kind") != "sweep_chunk" || read_attr_string(f, "complete") != "yes") return std::nullopt;
    ChunkHeader h;
    auto fp = read_attr_string(f, "job_fingerprint");
    auto c = read_attr_scalar<std::uint64_t>(f, "chunk");
    auto b = read_attr_scalar<std::uint64_t>(f, "begin");
    auto e = read_attr_scalar<std::uint64_t>(f, "end");
    auto ns = read_attr_scalar<std::uint64_t>(f, "n_steps");
    auto cs = read_attr_scalar<double>(f, "compute_seconds");
    if (!fp || !c || !b || !e || !ns || !cs || *e < *b) return std::nullopt;
    h.fingerprint = std::stoull(*fp, nullptr, 16);
    h.chunk = *c;
    h.begin = *b;
    h.end = *e;
    h.n_steps = *ns;
    h.compute_seconds = *cs;
    for (const char* name : {"V", "V_exact", "feasible", "status", "binding_leg", "binding_joint",
                             "binding_condition", "binding_phase"})
      if (H5Lexists(f, name, H5P_DEFAULT) <= 0 || dataset_length(f, name) != h.end - h.begin) return std::nullopt;
    if (h.n_steps > 0 && (H5Lexists(f, "trajectories", H5P_DEFAULT) <= 0 || read_design_index(f).size() != h.n_steps))
      return std::nullopt;
    return h;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void read_chunk_file(const std::string& path, SweepColumns& columns, StackedSteps* steps) {
  Handle f = open_file(path);
  auto b = read_attr_scalar<std::uint64_t>(f, "begin").value_or(0);
  auto e = read_attr_scalar<std::uint64_t>(f, "end").value_or(0);
  columns.resize(std::size_t(e - b));
  FieldSet fs;
  fs.open(f);
  fs.io({hsize_t(e - b)}, 0, columns, false);
  if (steps) {
    auto design = read_design_index(f);
    read_steps_group(f, design, 0, std::numeric_limits<std::uint64_t>::max() / 2, *steps);
  }
}

// ---- final sweep file --------------------------------------------------------------------------

struct SweepFileWriter::Impl {
  hid_t file = -1;  // owned by the caller's H5File
  SweepMeta meta;
  std::vector<hsize_t> shape;
  FieldSet fields;
  std::unique_ptr<StepsWriter> steps;
};

SweepFileWriter::SweepFileWriter(H5::H5File& file, const Job& job, const SweepMeta& meta) : impl_(new Impl) {
  try {
    impl_->meta = meta;
    impl_->file = file.getId();
    write_common_attributes(file, "sweep", job);
    meta_attributes(impl_->file, meta);
    for (const auto& a : meta.axes) impl_->shape.push_back(a.values.size());
    auto scales = write_axis_scales(impl_->file, meta);
    impl_->fields.create(impl_->file, impl_->shape, true);
    impl_->fields.attach(scales);
  } catch (...) {
    delete impl_;
    throw;
  }
}

SweepFileWriter::~SweepFileWriter() { delete impl_; }

void SweepFileWriter::write(std::uint64_t begin, const SweepColumns& columns) {
  impl_->fields.io(impl_->shape, begin, const_cast<SweepColumns&>(columns), true);
}

void SweepFileWriter::begin_steps(std::uint64_t count, int n_samples,
                                  std::function<Design(std::uint64_t)> design_of) {
  impl_->steps = std::make_unique<StepsWriter>(impl_->file, impl_->shape, axis_keys(impl_->meta),
                                               impl_->meta.trajectories, count, n_samples, true,
                                               std::move(design_of));
}

void SweepFileWriter::write_steps(const StackedSteps& steps) {
  if (!impl_->steps) throw std::runtime_error("write_steps before begin_steps");
  impl_->steps->append(steps);
}

void SweepFileWriter::finish(const SweepTiming& timing) {
  if (impl_->steps) impl_->steps->finish();
  timing_attributes(impl_->file, timing);
  impl_->steps.reset();
  impl_->fields = FieldSet{};
  check(H5Fflush(impl_->file, H5F_SCOPE_GLOBAL), "flush");
}

// ---- shard files -------------------------------------------------------------------------------

struct ShardFileWriter::Impl {
  hid_t file = -1;  // owned by the caller's H5File
  SweepMeta meta;
  std::vector<std::uint64_t> chunks;
  std::vector<double> chunk_seconds;
  hsize_t n_rows = 0, row = 0;
  FieldSet fields;
  Handle design;
  std::unique_ptr<StepsWriter> steps;
};

ShardFileWriter::ShardFileWriter(H5::H5File& file, const Job& job, const SweepMeta& meta, int k, int n,
                                 const std::vector<std::uint64_t>& chunks, std::uint64_t n_rows,
                                 std::uint64_t n_steps, int n_samples)
    : impl_(new Impl) {
  try {
    auto& I = *impl_;
    I.meta = meta;
    I.chunks = chunks;
    I.n_rows = n_rows;
    I.file = file.getId();
    write_common_attributes(file, "sweep_shard", job);
    meta_attributes(I.file, meta);
    attr_string(I.file, "shard", std::to_string(k) + "/" + std::to_string(n));
    attr_scalar<std::int32_t>(I.file, "shard_index", k);
    attr_scalar<std::int32_t>(I.file, "shard_count", n);
    attr_scalar<std::uint64_t>(I.file, "chunk_size", meta.chunk_size);
    attr_scalar<std::uint64_t>(I.file, "n_chunks", meta.n_chunks);
    write_axis_scales(I.file, meta);
    Handle cds = create_dataset<std::uint64_t>(I.file, "chunk", {hsize_t(chunks.size())});
    write_all(cds, chunks.data());
    units_and_description(cds, "1", "chunks of the grid held by this shard");
    check(H5DSset_scale(cds, "chunk"), "set scale chunk");
    I.design = create_dataset<std::int64_t>(I.file, "design", {hsize_t(n_rows)});
    units_and_description(I.design, "1", "linear grid index of each row");
    check(H5DSset_scale(I.design, "design"), "set scale design");
    I.fields.create(I.file, {hsize_t(n_rows)}, true);
    std::vector<Handle> scales;
    scales.push_back(Handle(H5Dopen2(I.file, "design", H5P_DEFAULT), H5Dclose, "open design"));
    I.fields.attach(scales);
    if (meta.trajectories == "all") {
      std::vector<hsize_t> shape;
      for (const auto& a : meta.axes) shape.push_back(a.values.size());
      I.steps = std::make_unique<StepsWriter>(I.file, shape, axis_keys(meta), "all", n_steps, n_samples);
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}

ShardFileWriter::~ShardFileWriter() { delete impl_; }

void ShardFileWriter::write_chunk(std::uint64_t begin, const SweepColumns& c, const StackedSteps* steps,
                                  double seconds) {
  auto& I = *impl_;
  const hsize_t n = c.size();
  if (I.row + n > I.n_rows) throw std::runtime_error("shard rows overflow");
  std::vector<std::int64_t> design(n);
  for (hsize_t i = 0; i < n; ++i) design[i] = std::int64_t(begin + i);
  io_box(I.design, {I.row}, {n}, design.data(), true);
  I.fields.io({I.n_rows}, I.row, const_cast<SweepColumns&>(c), true);
  if (I.steps && steps) I.steps->append(*steps);
  I.chunk_seconds.push_back(seconds);
  I.row += n;
}

void ShardFileWriter::finish(const SweepTiming& timing) {
  auto& I = *impl_;
  if (I.row != I.n_rows || I.chunk_seconds.size() != I.chunks.size())
    throw std::runtime_error("shard file incomplete");
  if (I.steps) I.steps->finish();
  I.steps.reset();
  Handle ds = create_dataset<double>(I.file, "chunk_compute_seconds", {hsize_t(I.chunks.size())});
  write_all(ds, I.chunk_seconds.data());
  units_and_description(ds, "s", "compute time of each chunk");
  check(H5DSattach_scale(ds, Handle(H5Dopen2(I.file, "chunk", H5P_DEFAULT), H5Dclose, "open chunk"), 0),
        "attach chunk");
  ds.reset();
  timing_attributes(I.file, timing);
  attr_string(I.file, "complete", "yes");
  I.fields = FieldSet{};
  I.design.reset();
  check(H5Fflush(I.file, H5F_SCOPE_GLOBAL), "flush");
}

namespace {
ShardInfo read_shard_info_open(hid_t f, const std::string& path) {
  auto bad = [&](const std::string& why) { return InputError(path + ": not a complete shard file (" + why + ")"); };
  if (read_attr_string(f, "kind") != "sweep_shard") throw bad("kind is not sweep_shard");
  if (read_attr_string(f, "complete") != "yes") throw bad("unfinished");
  ShardInfo s;
  auto fp = read_attr_string(f, "job_fingerprint");
  if (!fp) throw bad("no job_fingerprint");
  s.meta.fingerprint = std::stoull(*fp, nullptr, 16);
  s.meta.n_designs = read_attr_scalar<std::uint64_t>(f, "n_designs").value_or(0);
  s.meta.chunk_size = read_attr_scalar<std::uint64_t>(f, "chunk_size").value_or(0);
  s.meta.n_chunks = read_attr_scalar<std::uint64_t>(f, "n_chunks").value_or(0);
  s.meta.mode = read_attr_string(f, "mode").value_or("");
  s.meta.trajectories = read_attr_string(f, "trajectories").value_or("");
  for (const auto& key : split_lines(read_attr_string(f, "axes").value_or(""))) {
    s.meta.axes.push_back({key, read_all<double>(f, key.c_str())});
  }
  s.shard_index = read_attr_scalar<std::int32_t>(f, "shard_index").value_or(0);
  s.shard_count = read_attr_scalar<std::int32_t>(f, "shard_count").value_or(0);
  s.threads = read_attr_scalar<std::int32_t>(f, "threads").value_or(1);
  s.chunks = read_all<std::uint64_t>(f, "chunk");
  s.chunk_compute_seconds = read_all<double>(f, "chunk_compute_seconds");
  s.n_rows = dataset_length(f, "design");
  s.job_text = read_attr_string(f, "job_text").value_or("");
  s.job_path = read_attr_string(f, "job_path").value_or("");
  s.job_overrides = read_attr_string(f, "job_overrides").value_or("");
  return s;
}
}  // namespace

ShardInfo read_shard_info(const std::string& path) {
  QuietErrors quiet;
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": cannot open as an HDF5 file");
  Handle f(id, H5Fclose, "open");
  try {
    return read_shard_info_open(f, path);
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(path + ": not a complete shard file (" + e.what() + ")");
  }
}

struct ShardReader::Impl {
  Handle file;
  ShardInfo info;
  FieldSet fields;
  std::vector<std::int64_t> design;
};

ShardReader::ShardReader(const std::string& path) : impl_(new Impl) {
  try {
    impl_->info = read_shard_info(path);
    impl_->file = open_file(path);
    impl_->fields.open(impl_->file);
    impl_->design = read_design_index(impl_->file);
  } catch (...) {
    delete impl_;
    throw;
  }
}
ShardReader::~ShardReader() { delete impl_; }
const ShardInfo& ShardReader::info() const { return impl_->info; }

void ShardReader::read_rows(std::uint64_t row, std::uint64_t n, SweepColumns& columns) {
  columns.resize(std::size_t(n));
  impl_->fields.io({hsize_t(impl_->info.n_rows)}, row, columns, false);
}

void ShardReader::read_steps(std::uint64_t lo, std::uint64_t hi, StackedSteps& steps) {
  read_steps_group(impl_->file, impl_->design, lo, hi, steps);
}

std::uint64_t ShardReader::count_steps(std::uint64_t lo, std::uint64_t hi) {
  const auto& d = impl_->design;
  return std::uint64_t(std::lower_bound(d.begin(), d.end(), std::int64_t(hi)) -
                       std::lower_bound(d.begin(), d.end(), std::int64_t(lo)));
}

// ---- reading ---------------------------------------------------------------------------------

SweepFileContents read_sweep_file(const std::string& path) {
  QuietErrors quiet;
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) throw InputError(path + ": cannot open as an HDF5 file");
  Handle f(id, H5Fclose, "open");
  SweepFileContents c;
  c.kind = read_attr_string(f, "kind").value_or("");
  if (c.kind != "sweep") throw InputError(path + ": not a sweep file (kind \"" + c.kind + "\")");
  try {
    for (const auto& key : split_lines(read_attr_string(f, "axes").value_or("")))
      c.axes.push_back({key, read_all<double>(f, key.c_str())});
    c.V = read_all<double>(f, "V");
    c.status = read_all<std::int8_t>(f, "status");
  } catch (const std::exception& e) {
    throw InputError(path + ": damaged sweep file (" + e.what() + ")");
  }
  return c;
}

std::optional<std::string> read_root_string_attribute(const std::string& path, const std::string& name) {
  QuietErrors quiet;
  hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id < 0) return std::nullopt;
  Handle f(id, H5Fclose, "open");
  return read_attr_string(f, name.c_str());
}

}  // namespace pw
