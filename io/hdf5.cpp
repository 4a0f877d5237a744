// pipewalker/io/hdf5.cpp — the HDF5 layer (io/hdf5.hpp): C API only.
#include "io/hdf5.hpp"

#include "io/hdf5_chunk_codec.hpp"

#include <algorithm>
#include <cstring>

namespace pw::h5 {
namespace {

// HDF5's automatic error printing off, in every thread that calls HDF5 (the default error stack
// is per thread in a thread-safe build): errors become exceptions, never a diagnostic dump.
void quiet() {
  thread_local bool done = false;
  if (done) return;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  done = true;
}
// No H5close at exit: a file whose close failed (disk full) stays registered in HDF5 1.10, and
// the library's own shutdown would flush it again and crash (H5F__close_cb). Every file
// pipewalker keeps is closed, checked, before it is committed; at exit there is nothing left
// that HDF5 could still save. H5dont_atexit must come before any other HDF5 call.
[[maybe_unused]] const bool g_quiet_at_load = (H5dont_atexit(), quiet(), true);

struct Walk {
  std::vector<std::string> lines;
  std::string os_reason;
};

extern "C" herr_t walk_entry(unsigned, const H5E_error2_t* e, void* data) {
  auto* w = static_cast<Walk*>(data);
  std::string desc = e->desc ? e->desc : "";
  // The sec2 driver reports "..., errno = 28, error message = 'No space left on device', ...".
  const auto p = desc.find("error message = '");
  if (p != std::string::npos && w->os_reason.empty()) {
    const auto b = p + std::strlen("error message = '");
    const auto q = desc.find('\'', b);
    w->os_reason = desc.substr(b, q == std::string::npos ? std::string::npos : q - b);
  }
  char minor[128] = "";
  H5Eget_msg(e->min_num, nullptr, minor, sizeof minor);
  std::string line = desc.empty() ? std::string(minor) : desc;
  if (line.size() > 160) line = line.substr(0, 160) + "...";
  if (!line.empty() && (w->lines.empty() || w->lines.back() != line)) w->lines.push_back(line);
  return 0;
}

}  // namespace

void fail(const std::string& what) {
  Walk w;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_entry, &w);
  H5Eclear2(H5E_DEFAULT);
  std::string msg = "cannot " + what;
  if (!w.os_reason.empty()) {
    msg += ": " + w.os_reason;
  } else if (!w.lines.empty()) {
    // Outermost call first, then the innermost cause.
    msg += " (HDF5: " + w.lines.front();
    if (w.lines.size() > 1) msg += "; " + w.lines.back();
    msg += ")";
  }
  throw H5Error(msg, w.os_reason);
}

// ---- handle ----------------------------------------------------------------------------------

Handle::Handle(hid_t id, const std::string& what) : id_(id) {
  if (id < 0) fail(what);
}

namespace {
herr_t close_id(hid_t id) {
  switch (H5Iget_type(id)) {
    case H5I_FILE: return H5Fclose(id);
    case H5I_GROUP: return H5Gclose(id);
    case H5I_DATASET: return H5Dclose(id);
    case H5I_ATTR: return H5Aclose(id);
    case H5I_DATASPACE: return H5Sclose(id);
    case H5I_DATATYPE: return H5Tclose(id);
    case H5I_GENPROP_LST: return H5Pclose(id);
    default: return -1;
  }
}
}  // namespace

void Handle::reset() noexcept {
  if (id_ >= 0) {
    if (close_id(id_) < 0) H5Eclear2(H5E_DEFAULT);
  }
  id_ = H5I_INVALID_HID;
}

void Handle::close(const std::string& what) {
  if (id_ < 0) return;
  const hid_t id = id_;
  id_ = H5I_INVALID_HID;
  if (close_id(id) < 0) fail(what);
}

// ---- types -----------------------------------------------------------------------------------

#define PW_H5_TYPE(T, FILE, MEM)                   \
  template <> hid_t mem_type<T>() { return MEM; }  \
  template <> hid_t file_type<T>() { return FILE; }
PW_H5_TYPE(double, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE)
PW_H5_TYPE(float, H5T_IEEE_F32LE, H5T_NATIVE_FLOAT)
PW_H5_TYPE(std::int8_t, H5T_STD_I8LE, H5T_NATIVE_INT8)
PW_H5_TYPE(std::int16_t, H5T_STD_I16LE, H5T_NATIVE_INT16)
PW_H5_TYPE(std::int32_t, H5T_STD_I32LE, H5T_NATIVE_INT32)
PW_H5_TYPE(std::int64_t, H5T_STD_I64LE, H5T_NATIVE_INT64)
PW_H5_TYPE(std::uint8_t, H5T_STD_U8LE, H5T_NATIVE_UINT8)
PW_H5_TYPE(std::uint16_t, H5T_STD_U16LE, H5T_NATIVE_UINT16)
PW_H5_TYPE(std::uint32_t, H5T_STD_U32LE, H5T_NATIVE_UINT32)
PW_H5_TYPE(std::uint64_t, H5T_STD_U64LE, H5T_NATIVE_UINT64)
#undef PW_H5_TYPE

Handle utf8_string_type() {
  Handle t(H5Tcopy(H5T_C_S1), "copy the string type");
  check(H5Tset_size(t, H5T_VARIABLE), "set a string size");
  check(H5Tset_cset(t, H5T_CSET_UTF8), "set a string charset");
  return t;
}

// ---- files -----------------------------------------------------------------------------------

namespace {
Handle file_access() {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS), "create a file access list");
  // Closing a file closes everything still open in it: no object outlives a failed close, so
  // nothing is left for H5close at exit to flush into a full disk.
  check(H5Pset_fclose_degree(fapl, H5F_CLOSE_STRONG), "set the close degree");
  return fapl;
}
}  // namespace

Handle create_file(const std::string& path) {
  quiet();
  Handle fapl = file_access();
  return Handle(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl), "create '" + path + "'");
}

Handle open_file(const std::string& path) {
  quiet();
  Handle fapl = file_access();
  return Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl), "open '" + path + "' as an HDF5 file");
}

std::optional<Handle> try_open_file(const std::string& path) {
  quiet();
  Handle fapl = file_access();
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  if (id < 0) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  return Handle(id, "open");
}

void close_file(Handle& file, const std::string& path) {
  if (!file.valid()) return;
  const hid_t id = file.get();
  if (H5Fflush(id, H5F_SCOPE_LOCAL) < 0) {
    try {
      fail("write '" + path + "'");
    } catch (...) {
      // Discard what cannot be written: the strong close releases every object; its own error
      // (the same full disk) is dropped, the first one is reported.
      file.reset();
      H5Eclear2(H5E_DEFAULT);
      throw;
    }
  }
  file.close("write '" + path + "'");
}

Handle create_group(hid_t loc, const std::string& name) {
  return Handle(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "create group " + name);
}
Handle open_group(hid_t loc, const std::string& name) {
  return Handle(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "open group " + name);
}
bool exists(hid_t loc, const std::string& name) {
  const htri_t r = H5Lexists(loc, name.c_str(), H5P_DEFAULT);
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

// ---- attributes ------------------------------------------------------------------------------

namespace {
Handle fresh_attr(hid_t obj, const std::string& name, hid_t type, hid_t space) {
  if (H5Aexists(obj, name.c_str()) > 0) check(H5Adelete(obj, name.c_str()), "replace attribute " + name);
  return Handle(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), "create attribute " + name);
}
}  // namespace

void set_attr(hid_t obj, const std::string& name, std::string_view value) {
  Handle t = utf8_string_type();
  Handle space(H5Screate(H5S_SCALAR), "create a dataspace");
  Handle a = fresh_attr(obj, name, t, space);
  const std::string s(value);
  const char* p = s.c_str();
  check(H5Awrite(a, t, &p), "write attribute " + name);
}
void set_attr(hid_t obj, const std::string& name, const char* value) { set_attr(obj, name, std::string_view(value)); }
void set_attr(hid_t obj, const std::string& name, const std::string& value) {
  set_attr(obj, name, std::string_view(value));
}

template <class T>
  requires std::is_arithmetic_v<T>
void set_attr(hid_t obj, const std::string& name, T value) {
  Handle space(H5Screate(H5S_SCALAR), "create a dataspace");
  Handle a = fresh_attr(obj, name, file_type<T>(), space);
  check(H5Awrite(a, mem_type<T>(), &value), "write attribute " + name);
}

template <class T>
void set_attr_array(hid_t obj, const std::string& name, std::span<const T> values) {
  const hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr), "create a dataspace");
  Handle a = fresh_attr(obj, name, file_type<T>(), space);
  check(H5Awrite(a, mem_type<T>(), values.data()), "write attribute " + name);
}

bool has_attr(hid_t obj, const std::string& name) {
  const htri_t r = H5Aexists(obj, name.c_str());
  if (r < 0) H5Eclear2(H5E_DEFAULT);
  return r > 0;
}

std::optional<std::string> get_attr_string(hid_t obj, const std::string& name) {
  if (!has_attr(obj, name)) return std::nullopt;
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  Handle ft(H5Aget_type(a), "get the type of attribute " + name);
  if (H5Tget_class(ft) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(ft) > 0) {
    Handle t = utf8_string_type();
    char* p = nullptr;
    check(H5Aread(a, t, &p), "read attribute " + name);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  std::string s(H5Tget_size(ft), '\0');
  check(H5Aread(a, ft, s.data()), "read attribute " + name);
  s.resize(std::strlen(s.c_str()));
  return s;
}

template <class T>
std::optional<T> get_attr(hid_t obj, const std::string& name) {
  if (!has_attr(obj, name)) return std::nullopt;
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  Handle space(H5Aget_space(a), "get the space of attribute " + name);
  if (H5Sget_simple_extent_npoints(space) != 1) return std::nullopt;
  T v{};
  if (H5Aread(a, mem_type<T>(), &v) < 0) {
    H5Eclear2(H5E_DEFAULT);
    return std::nullopt;
  }
  return v;
}

template <class T>
std::vector<T> get_attr_array(hid_t obj, const std::string& name) {
  if (!has_attr(obj, name)) return {};
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), "open attribute " + name);
  Handle space(H5Aget_space(a), "get the space of attribute " + name);
  std::vector<T> v(std::size_t(std::max<hssize_t>(H5Sget_simple_extent_npoints(space), 0)));
  if (!v.empty()) check(H5Aread(a, mem_type<T>(), v.data()), "read attribute " + name);
  return v;
}

// ---- datasets --------------------------------------------------------------------------------

namespace {
std::vector<hsize_t> default_chunk(const std::vector<hsize_t>& dims, std::size_t element_size) {
  const hsize_t target = std::max<hsize_t>(1, 65536 / element_size);  // elements per chunk
  std::vector<hsize_t> c(dims.size(), 1);
  hsize_t n = 1;
  for (std::size_t k = dims.size(); k-- > 0;) {
    const hsize_t d = std::max<hsize_t>(dims[k], 1);
    if (n * d <= target) {
      c[k] = d;
      n *= d;
    } else {
      c[k] = std::max<hsize_t>(1, target / n);
      break;
    }
  }
  return c;
}

// `checksum` false: variable-length strings, which HDF5 refuses to filter (H5Z_ignore_filters).
Handle create_with(hid_t loc, const std::string& name, hid_t type, std::size_t element_size,
                   const std::vector<hsize_t>& dims, std::vector<hsize_t> chunk, bool compress, bool checksum = true,
                   hid_t fill_type = H5I_INVALID_HID, const void* fill = nullptr) {
  std::vector<hsize_t> maxdims = dims;
  for (auto& m : maxdims)
    if (m == 0) m = H5S_UNLIMITED;
  if (chunk.empty()) chunk = default_chunk(dims, element_size);
  for (std::size_t k = 0; k < chunk.size(); ++k) {
    chunk[k] = std::max<hsize_t>(chunk[k], 1);
    if (dims[k] > 0) chunk[k] = std::min(chunk[k], dims[k]);
  }
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), maxdims.data()), "create a dataspace");
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), "create a dataset property list");
  if (!dims.empty()) {
    check(H5Pset_chunk(dcpl, int(chunk.size()), chunk.data()), "chunk dataset " + name);
    if (compress) {
      check(H5Pset_shuffle(dcpl), "set shuffle");
      check(H5Pset_deflate(dcpl, 1), "set deflate");
    }
    if (checksum) check(H5Pset_fletcher32(dcpl), "checksum dataset " + name);
  }
  // Every element gets written: no fill pass (it would double the I/O of large grids). HDF5
  // requires one for variable-length strings (a few labels).
  if (checksum) check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "set the fill time");
  if (fill) check(H5Pset_fill_value(dcpl, fill_type, fill), "set the fill value of " + name);
  return Handle(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create dataset " + name);
}

hsize_t count_of(const std::vector<hsize_t>& dims) {
  hsize_t n = 1;
  for (auto d : dims) n *= d;
  return n;
}
}  // namespace

template <class T>
Handle create_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims, std::vector<hsize_t> chunk,
                      bool compress, std::optional<T> fill) {
  return create_with(loc, name, file_type<T>(), sizeof(T), dims, std::move(chunk), compress, true, mem_type<T>(),
                     fill ? &*fill : nullptr);
}

void describe(hid_t obj, std::string_view units, std::string_view long_name) {
  set_attr(obj, "units", units);
  set_attr(obj, "long_name", long_name);
}

template <class T>
Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims, const T* data,
                     std::string_view units, std::string_view long_name) {
  Handle ds = create_dataset<T>(loc, name, dims);
  if (count_of(dims) > 0)
    check(H5Dwrite(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write dataset " + name);
  describe(ds, units, long_name);
  return ds;
}

template <class T>
Handle write_coordinate(hid_t loc, const std::string& name, std::span<const T> values, std::string_view units,
                        std::string_view long_name) {
  Handle ds = write_dataset<T>(loc, name, {hsize_t(values.size())}, values.data(), units, long_name);
  set_scale(ds, name);
  return ds;
}

Handle write_string_coordinate(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                               std::string_view long_name) {
  Handle ds = write_strings(loc, name, values, long_name);
  set_scale(ds, name);
  return ds;
}

Handle write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                     std::string_view long_name) {
  // Variable-length UTF-8: the one string type of netCDF-4 (NC_STRING), so netCDF-C and
  // everything built on it read the words (fixed-length strings it reads wrongly or crashes on).
  const hsize_t n = values.size();
  Handle t = utf8_string_type();
  Handle ds = create_with(loc, name, t, sizeof(char*), {n}, {}, false, false);
  std::vector<const char*> p;
  p.reserve(values.size());
  for (const auto& v : values) p.push_back(v.c_str());
  if (n > 0) check(H5Dwrite(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "write dataset " + name);
  describe(ds, "1", long_name);
  // HDF5 filters no variable-length data: the words carry their checksum as an attribute.
  set_attr<std::uint32_t>(ds, kStringsChecksum, strings_checksum(values));
  return ds;
}

std::uint32_t strings_checksum(const std::vector<std::string>& values) {
  std::vector<std::uint8_t> bytes;
  for (const auto& v : values) {
    bytes.insert(bytes.end(), v.begin(), v.end());
    bytes.push_back(0);
  }
  return hdf5_fletcher32(bytes);
}

std::vector<std::string> read_strings(hid_t loc, const std::string& name) {
  Handle ds = open_dataset(loc, name);
  Handle ft(H5Dget_type(ds), "get the type of " + name);
  const hsize_t n = count_of(shape(ds));
  std::vector<std::string> out;
  if (H5Tis_variable_str(ft) > 0) {
    Handle t = utf8_string_type();
    std::vector<char*> p(n, nullptr);
    if (n > 0) check(H5Dread(ds, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), "read " + name);
    for (char* s : p) {
      out.emplace_back(s ? s : "");
      H5free_memory(s);
    }
    return out;
  }
  const std::size_t w = H5Tget_size(ft);
  std::string buf(std::size_t(n) * w, '\0');
  if (n > 0) check(H5Dread(ds, ft, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()), "read " + name);
  for (hsize_t i = 0; i < n; ++i) {
    std::string s = buf.substr(std::size_t(i) * w, w);
    s.resize(std::strlen(s.c_str()));
    out.push_back(s);
  }
  return out;
}

void attach(hid_t dataset, hid_t scale, unsigned dim) {
  check(H5DSattach_scale(dataset, scale, dim), "attach a dimension scale to dimension " + std::to_string(dim));
}
void set_scale(hid_t dataset, const std::string& name) {
  check(H5DSset_scale(dataset, name.c_str()), "make " + name + " a dimension scale");
}

Handle open_dataset(hid_t loc, const std::string& name) {
  return Handle(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name);
}

std::vector<hsize_t> shape(hid_t ds) {
  Handle space(H5Dget_space(ds), "get a dataspace");
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) fail("get a rank");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return dims;
}

namespace {
template <class T>
void io_box(hid_t ds, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, T* data, bool write) {
  const hsize_t n = count_of(count);
  if (n == 0) return;
  Handle fspace(H5Dget_space(ds), "get a dataspace");
  check(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select");
  // Memory space of the box's own shape: HDF5 then maps whole chunks instead of iterating
  // the selection element by element (what a rank mismatch costs).
  Handle mspace(H5Screate_simple(int(count.size()), count.data(), nullptr), "create a dataspace");
  if (write)
    check(H5Dwrite(ds, mem_type<T>(), mspace, fspace, H5P_DEFAULT, data), "write");
  else
    check(H5Dread(ds, mem_type<T>(), mspace, fspace, H5P_DEFAULT, data), "read");
}

// The linear range [b, e) of a C-order array of `shape` as at most 2d-1 boxes, in order.
struct Box {
  std::vector<hsize_t> start, count;
};
void boxes_of_range(const std::vector<hsize_t>& shape, std::size_t k, std::vector<hsize_t>& prefix, hsize_t b,
                    hsize_t e, std::vector<Box>& out) {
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
    off += count_of(b.count);
  }
}
}  // namespace

template <class T>
void write_box(hid_t ds, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, const T* data) {
  io_box(ds, start, count, const_cast<T*>(data), true);
}
template <class T>
void read_box(hid_t ds, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, T* data) {
  io_box(ds, start, count, data, false);
}
template <class T>
void write_linear(hid_t ds, const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, const T* data) {
  io_linear(ds, shape, begin, n, const_cast<T*>(data), true);
}
template <class T>
void read_linear(hid_t ds, const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, T* data) {
  io_linear(ds, shape, begin, n, data, false);
}

template <class T>
std::vector<T> read_all(hid_t loc, const std::string& name) {
  Handle ds = open_dataset(loc, name);
  std::vector<T> v(std::size_t(count_of(shape(ds))));
  if (!v.empty()) check(H5Dread(ds, mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

// ---- checks ----------------------------------------------------------------------------------

namespace {
bool is_variable_string(hid_t ds) {
  const hid_t t = H5Dget_type(ds);
  if (t < 0) return false;
  const bool vlen = H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0;
  H5Tclose(t);
  return vlen;
}
struct Visit {
  std::vector<std::string> missing;
  bool ok = true;
};
extern "C" herr_t visit_object(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto* v = static_cast<Visit*>(data);
  if (info->type != H5O_TYPE_DATASET) return 0;
  const hid_t ds = H5Dopen2(root, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  const hid_t dcpl = H5Dget_create_plist(ds);
  bool has = false;
  if (dcpl >= 0) {
    const int n = H5Pget_nfilters(dcpl);
    for (int i = 0; i < n; ++i) {
      unsigned flags = 0;
      size_t nelmts = 0;
      char fname[64];
      unsigned fconfig = 0;
      if (H5Pget_filter2(dcpl, unsigned(i), &flags, &nelmts, nullptr, sizeof fname, fname, &fconfig) ==
          H5Z_FILTER_FLETCHER32)
        has = true;
    }
    H5Pclose(dcpl);
  }
  // Scalar (rank-0) datasets cannot be chunked; pipewalker writes none. Variable-length
  // strings cannot be filtered (HDF5 refuses): their readers check the words instead.
  if (!has && !is_variable_string(ds)) {
    v->ok = false;
    v->missing.emplace_back(name);
  }
  H5Dclose(ds);
  return 0;
}
}  // namespace

bool all_checksummed(hid_t file, std::vector<std::string>* missing) {
  Visit v;
  check(H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_NATIVE, visit_object, &v, H5O_INFO_BASIC), "visit the file");
  if (missing) *missing = v.missing;
  return v.ok;
}

// ---- instantiations --------------------------------------------------------------------------

#define PW_H5_INSTANTIATE(T)                                                                                      \
  template void set_attr<T>(hid_t, const std::string&, T);                                                        \
  template void set_attr_array<T>(hid_t, const std::string&, std::span<const T>);                                 \
  template std::optional<T> get_attr<T>(hid_t, const std::string&);                                               \
  template std::vector<T> get_attr_array<T>(hid_t, const std::string&);                                           \
  template Handle create_dataset<T>(hid_t, const std::string&, const std::vector<hsize_t>&, std::vector<hsize_t>, \
                                    bool, std::optional<T>);                                                      \
  template Handle write_dataset<T>(hid_t, const std::string&, const std::vector<hsize_t>&, const T*,              \
                                   std::string_view, std::string_view);                                           \
  template Handle write_coordinate<T>(hid_t, const std::string&, std::span<const T>, std::string_view,            \
                                      std::string_view);                                                          \
  template void write_box<T>(hid_t, const std::vector<hsize_t>&, const std::vector<hsize_t>&, const T*);          \
  template void read_box<T>(hid_t, const std::vector<hsize_t>&, const std::vector<hsize_t>&, T*);                 \
  template void write_linear<T>(hid_t, const std::vector<hsize_t>&, hsize_t, hsize_t, const T*);                  \
  template void read_linear<T>(hid_t, const std::vector<hsize_t>&, hsize_t, hsize_t, T*);                         \
  template std::vector<T> read_all<T>(hid_t, const std::string&);
PW_H5_INSTANTIATE(double)
PW_H5_INSTANTIATE(float)
PW_H5_INSTANTIATE(std::int8_t)
PW_H5_INSTANTIATE(std::int16_t)
PW_H5_INSTANTIATE(std::int32_t)
PW_H5_INSTANTIATE(std::int64_t)
PW_H5_INSTANTIATE(std::uint8_t)
PW_H5_INSTANTIATE(std::uint16_t)
PW_H5_INSTANTIATE(std::uint32_t)
PW_H5_INSTANTIATE(std::uint64_t)
#undef PW_H5_INSTANTIATE

}  // namespace pw::h5
