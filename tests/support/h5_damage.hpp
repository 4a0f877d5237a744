// Test helpers: damage an HDF5 file the way a disk or a user would (issue 22's reproductions):
// bytes flipped inside one chunk of one dataset (its Fletcher32 then fails), an attribute
// removed or rewritten, a table's values rewritten through HDF5 (checksums recomputed).
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace pw_test {

// Changes (XOR 0x5A) `n` bytes in the middle of chunk `index` (storage order) of dataset `name`; false if the
// dataset has no such chunk.
inline bool flip_chunk_bytes(const std::string& file, const std::string& name, hsize_t index = 0, int n = 8) {
  haddr_t addr = 0;
  hsize_t size = 0;
  {
    hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) return false;
    hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
    if (ds < 0) {
      H5Fclose(f);
      return false;
    }
    hid_t space = H5Dget_space(ds);
    std::vector<hsize_t> offset(std::size_t(H5Sget_simple_extent_ndims(space)) + 1);
    unsigned mask = 0;
    const herr_t r = H5Dget_chunk_info(ds, space, index, offset.data(), &mask, &addr, &size);
    H5Sclose(space);
    H5Dclose(ds);
    H5Fclose(f);
    if (r < 0 || size == 0) return false;
  }
  std::fstream io(file, std::ios::in | std::ios::out | std::ios::binary);
  const auto at = std::streamoff(addr + size / 2);
  std::vector<char> b(static_cast<std::size_t>(n), 0);
  io.seekg(at);
  io.read(b.data(), n);
  for (char& c : b) c = char(c ^ 0x5A);  // not ~c: Fletcher32 cannot tell a 0x0000 word from 0xFFFF
  io.seekp(at);
  io.write(b.data(), n);
  return bool(io);
}

// Stores chunk 0 of dataset `name` again (H5Dwrite_chunk) with the lowest bit of every element
// changed and a filter mask that says every filter, its Fletcher32 included, was skipped: H5Dread then
// returns the changed values without an error. False if the dataset has no such chunk.
inline bool store_chunk_skipping_its_checksum(const std::string& file, const std::string& name) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  bool ok = false;
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    hid_t space = H5Dget_space(ds);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> offset(std::size_t(rank > 0 ? rank : 1), 0);
    hsize_t size = 0;
    if (rank > 0 && H5Dget_chunk_storage_size(ds, offset.data(), &size) >= 0 && size > 4) {
      std::vector<unsigned char> bytes(size);
      std::uint32_t mask = 0;
      if (H5Dread_chunk(ds, H5P_DEFAULT, offset.data(), &mask, bytes.data()) >= 0 && mask == 0) {
        bytes.resize(bytes.size() - 4);  // the Fletcher32 goes (an uncompressed chunk: the raw bytes stay)
        hid_t type = H5Dget_type(ds);
        const std::size_t element = H5Tget_size(type);
        H5Tclose(type);
        // the lowest bit of every element (little-endian): values that stay plausible
        for (std::size_t i = 0; element > 0 && i < bytes.size(); i += element) bytes[i] ^= 0x01;
        ok = H5Dwrite_chunk(ds, H5P_DEFAULT, 0xFFFFFFFFu, offset.data(), bytes.size(), bytes.data()) >= 0;
      }
    }
    H5Sclose(space);
    H5Dclose(ds);
  }
  return H5Fclose(f) >= 0 && ok;
}

// Removes root attribute `attr`.
inline bool delete_root_attribute(const std::string& file, const std::string& attr) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  const bool ok = H5Adelete(f, attr.c_str()) >= 0;
  H5Fclose(f);
  return ok;
}

// Sets root string attribute `attr` to `value` (replacing it).
inline bool set_root_string(const std::string& file, const std::string& attr, const std::string& value) {
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  if (H5Aexists(f, attr.c_str()) > 0) H5Adelete(f, attr.c_str());
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, value.size());
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(f, attr.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT);
  const bool ok = a >= 0 && H5Awrite(a, t, value.data()) >= 0;
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
  H5Fclose(f);
  return ok;
}

// A 2-d uint64 table (a chunk file's encoded_steps/chunks), row by row.
inline std::vector<std::vector<std::uint64_t>> read_u64_table(const std::string& file, const std::string& name) {
  std::vector<std::vector<std::uint64_t>> rows;
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return rows;
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (ds >= 0) {
    hid_t sp = H5Dget_space(ds);
    hsize_t dims[2] = {0, 0};
    if (H5Sget_simple_extent_ndims(sp) == 2 && H5Sget_simple_extent_dims(sp, dims, nullptr) == 2) {
      std::vector<std::uint64_t> v(std::size_t(dims[0] * dims[1]));
      if (v.empty() || H5Dread(ds, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0)
        for (hsize_t r = 0; r < dims[0]; ++r) rows.emplace_back(v.begin() + std::ptrdiff_t(r * dims[1]), v.begin() + std::ptrdiff_t((r + 1) * dims[1]));
    }
    H5Sclose(sp);
    H5Dclose(ds);
  }
  H5Fclose(f);
  return rows;
}

// Sets column `column` of the rows of 2-d uint64 table `name` whose first column is `key` to
// `value`, through HDF5 (checksums recomputed); false if no row matched.
inline bool rewrite_u64_table_column(const std::string& file, const std::string& name, std::uint64_t key,
                                     std::size_t column, std::uint64_t value) {
  std::vector<std::uint64_t> v;
  bool matched = false;
  for (auto& row : read_u64_table(file, name)) {
    if (column >= row.size()) return false;
    if (row[0] == key) row[column] = value, matched = true;
    v.insert(v.end(), row.begin(), row.end());
  }
  if (!matched) return false;
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (f < 0) return false;
  hid_t ds = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const bool ok = ds >= 0 && H5Dwrite(ds, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) >= 0;
  if (ds >= 0) H5Dclose(ds);
  H5Fclose(f);
  return ok;
}

}  // namespace pw_test
