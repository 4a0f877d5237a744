// pipewalker/io/hdf5.hpp — the one HDF5 layer: the C API (H5F/H5D/H5A/H5S/H5T/H5P and the HL
// dimension scales H5DS*) behind one RAII handle and a few helpers. Nothing else in the
// project includes hdf5.h.
//
// Errors: HDF5's automatic error printing is off (set once when the library loads); a failed
// call throws H5Error whose message is the operation, the path, HDF5's error stack walked into
// one line, and the operating system's reason ("No space left on device") when there is one.
// Every dataset is chunked and carries the Fletcher32 checksum; every read verifies it (a
// mismatch is an H5Error: the data is damaged).
#pragma once

#include <hdf5.h>
#include <hdf5_hl.h>

#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace pw::h5 {

// A failed HDF5 call. `os_reason()` is the OS's strerror text if HDF5 reported one ("" else).
class H5Error : public std::runtime_error {
 public:
  H5Error(const std::string& message, std::string os_reason)
      : std::runtime_error(message), os_reason_(std::move(os_reason)) {}
  const std::string& os_reason() const { return os_reason_; }

 private:
  std::string os_reason_;
};

// Throws H5Error("cannot <what>: <HDF5's error stack>") for the error just raised.
[[noreturn]] void fail(const std::string& what);
inline herr_t check(herr_t r, const std::string& what) {
  if (r < 0) fail(what);
  return r;
}

// Move-only owner of one HDF5 identifier; closed with the close call of its kind (file, group,
// dataset, attribute, dataspace, datatype, property list) found by H5Iget_type.
class Handle {
 public:
  Handle() = default;
  // Takes ownership of `id`; throws H5Error("cannot <what>") if id < 0.
  Handle(hid_t id, const std::string& what);
  ~Handle() { reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.id_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  // Closes (errors ignored: destructors and unwinding).
  void reset() noexcept;
  // Closes and reports failure: a file whose close fails has not reached the disk.
  void close(const std::string& what);
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

// ---- types -----------------------------------------------------------------------------------

template <class T> hid_t mem_type();   // H5T_NATIVE_*
template <class T> hid_t file_type();  // little-endian, fixed width
Handle utf8_string_type();             // variable-length UTF-8

// ---- files -----------------------------------------------------------------------------------

Handle create_file(const std::string& path);  // truncates; throws H5Error naming path
Handle open_file(const std::string& path);    // read-only; throws H5Error naming path
// nullopt if `path` cannot be opened as HDF5 (no error raised).
std::optional<Handle> try_open_file(const std::string& path);
// H5Fclose, checked: throws H5Error naming the path (the file is then incomplete).
void close_file(Handle& file, const std::string& path);

Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
bool exists(hid_t loc, const std::string& name);  // a link `name` in loc

// ---- attributes (an existing one of the same name is replaced) -------------------------------

void set_attr(hid_t obj, const std::string& name, std::string_view value);
void set_attr(hid_t obj, const std::string& name, const char* value);
void set_attr(hid_t obj, const std::string& name, const std::string& value);
template <class T>
  requires std::is_arithmetic_v<T>
void set_attr(hid_t obj, const std::string& name, T value);
template <class T> void set_attr_array(hid_t obj, const std::string& name, std::span<const T> values);
bool has_attr(hid_t obj, const std::string& name);
std::optional<std::string> get_attr_string(hid_t obj, const std::string& name);
template <class T> std::optional<T> get_attr(hid_t obj, const std::string& name);
template <class T> std::vector<T> get_attr_array(hid_t obj, const std::string& name);

// ---- datasets --------------------------------------------------------------------------------

// A dataset of `dims`, chunked (chunk shape `chunk`, or one chosen from dims when empty:
// consecutive C-order runs of about 64 KiB) with Fletcher32 (and shuffle + deflate level 1 when
// `compress`). Zero-length dimensions are extendible so they can be chunked.
// `fill`: the dataset's fill value (HDF5's, as netCDF-4 writes it with the attribute _FillValue).
template <class T>
Handle create_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims,
                      std::vector<hsize_t> chunk = {}, bool compress = false, std::optional<T> fill = std::nullopt);
// The same, written from contiguous row-major `data` (all of it), with units and long_name.
template <class T>
Handle write_dataset(hid_t loc, const std::string& name, const std::vector<hsize_t>& dims, const T* data,
                     std::string_view units, std::string_view long_name);
// A 1-d coordinate: written, units/long_name, and made a dimension scale named `name`.
template <class T>
Handle write_coordinate(hid_t loc, const std::string& name, std::span<const T> values, std::string_view units,
                        std::string_view long_name);
// A 1-d dataset of strings: variable-length UTF-8 (netCDF-4's NC_STRING: every netCDF reader
// and h5py give the words), units "1" and long_name.
Handle write_strings(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                     std::string_view long_name);
// The same, made a dimension scale named `name` (a label coordinate).
Handle write_string_coordinate(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                               std::string_view long_name);
std::vector<std::string> read_strings(hid_t loc, const std::string& name);  // fixed or variable length
// HDF5 filters no variable-length data, so a string dataset carries the Fletcher-32 of its words
// (each followed by a NUL) in the attribute kStringsChecksum; readers verify it (io/file_verify).
inline constexpr const char* kStringsChecksum = "pipewalker_fletcher32";
std::uint32_t strings_checksum(const std::vector<std::string>& values);

void describe(hid_t obj, std::string_view units, std::string_view long_name);  // units, long_name
void attach(hid_t dataset, hid_t scale, unsigned dim);                          // H5DSattach_scale
void set_scale(hid_t dataset, const std::string& name);                         // H5DSset_scale

Handle open_dataset(hid_t loc, const std::string& name);
std::vector<hsize_t> shape(hid_t dataset);
// The box [start, start + count) of `ds` from/into contiguous memory.
template <class T>
void write_box(hid_t ds, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, const T* data);
template <class T>
void read_box(hid_t ds, const std::vector<hsize_t>& start, const std::vector<hsize_t>& count, T* data);
// The C-order linear range [begin, begin + n) of a dataset of `shape`, as hyperslab boxes.
template <class T>
void write_linear(hid_t ds, const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, const T* data);
template <class T>
void read_linear(hid_t ds, const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, T* data);
// The whole dataset (checksums verified).
template <class T> std::vector<T> read_all(hid_t loc, const std::string& name);

// True if every dataset in the file (recursively) is chunked with Fletcher32 (for tests and
// `verify`); `missing` gets the names of those that are not.
bool all_checksummed(hid_t file, std::vector<std::string>* missing = nullptr);

}  // namespace pw::h5
