// Test helpers: a whole HDF5 file as text to compare (every dataset's shape, type and bytes read
// through HDF5, checksums verified; the root attributes), and the comparison of two files'
// datasets (a run against the uninterrupted / one-machine / other-thread-count run).
#pragma once

#include <hdf5.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace pw_test {

// Every dataset of a file (recursively): path -> shape, type (class/size/sign) and raw bytes;
// empty if the file does not open.
inline std::map<std::string, std::string> datasets(const std::string& path) {
  std::map<std::string, std::string> out;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  auto cb = [](hid_t loc, const char* name, const H5O_info_t* info, void* data) -> herr_t {
    if (info->type != H5O_TYPE_DATASET) return 0;
    auto& m = *static_cast<std::map<std::string, std::string>*>(data);
    hid_t ds = H5Dopen2(loc, name, H5P_DEFAULT);
    hid_t type = H5Dget_type(ds);
    hid_t space = H5Dget_space(ds);
    int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(std::size_t(std::max(rank, 0)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    std::string key = "shape";
    for (auto d : dims) {  // appended piece by piece: GCC 12 bug 105329 warns on " " + std::to_string(d)
      key += ' ';
      key += std::to_string(d);
    }
    const std::size_t n = std::size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type);
    std::string bytes(n, '\0');
    if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {  // labels: the words, not pointers
      std::vector<char*> p(std::size_t(H5Sget_simple_extent_npoints(space)), nullptr);
      bytes.clear();
      if (!p.empty() && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0) bytes = "<unreadable>";
      for (char* s : p) bytes += std::string(s ? s : "") + '\0';
      if (!p.empty()) H5Dvlen_reclaim(type, space, H5P_DEFAULT, p.data());
    } else if (n && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0) {
      bytes = "<unreadable>";
    }
    key += " type " + std::to_string(H5Tget_class(type)) + "/" + std::to_string(H5Tget_size(type)) + "/" +
           std::to_string(H5Tget_sign(type)) + " ";
    m[name] = key + bytes;
    H5Sclose(space);
    H5Tclose(type);
    H5Dclose(ds);
    return 0;
  };
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, cb, &out, H5O_INFO_BASIC);
  H5Fclose(f);
  return out;
}

// Root attributes as text (strings read as strings, numbers as raw bytes).
inline std::map<std::string, std::string> root_attributes(const std::string& path) {
  std::map<std::string, std::string> out;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return out;
  auto cb = [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
    auto& m = *static_cast<std::map<std::string, std::string>*>(data);
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    hid_t type = H5Aget_type(a);
    if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {
      char* s = nullptr;
      hid_t mt = H5Tcopy(type);
      H5Aread(a, mt, &s);
      m[name] = s ? s : "";
      H5free_memory(s);
      H5Tclose(mt);
    } else {
      hid_t space = H5Aget_space(a);
      std::string bytes(std::size_t(H5Sget_simple_extent_npoints(space)) * H5Tget_size(type), '\0');
      H5Aread(a, type, bytes.data());
      m[name] = bytes;
      H5Sclose(space);
    }
    H5Tclose(type);
    H5Aclose(a);
    return 0;
  };
  H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_INC, nullptr, cb, &out);
  H5Fclose(f);
  return out;
}

// Both files hold the same datasets, each of the same shape, type and bytes.
inline void expect_same_datasets(const std::string& a, const std::string& b) {
  const auto da = datasets(a), db = datasets(b);
  ASSERT_FALSE(da.empty()) << a;
  ASSERT_FALSE(db.empty()) << b;
  std::vector<std::string> na, nb;
  for (const auto& [k, v] : da) na.push_back(k);
  for (const auto& [k, v] : db) nb.push_back(k);
  ASSERT_EQ(na, nb) << a << " vs " << b;
  for (const auto& [k, v] : da) EXPECT_TRUE(v == db.at(k)) << "dataset " << k << " differs: " << a << " vs " << b;
}

}  // namespace pw_test
