// Test helpers: reading HDF5 files through the project's C layer (io/hdf5.hpp).
#pragma once

#include <string>
#include <vector>

#include "io/hdf5.hpp"

namespace pw_test {

inline std::string attr_string(hid_t obj, const std::string& name) {
  return pw::h5::get_attr_string(obj, name).value_or("<missing " + name + ">");
}
inline double attr_double(hid_t obj, const std::string& name) { return pw::h5::get_attr<double>(obj, name).value_or(-999.0); }
inline std::vector<hsize_t> dims_of(hid_t loc, const std::string& name) {
  return pw::h5::shape(pw::h5::open_dataset(loc, name));
}
inline std::vector<double> read_doubles(hid_t loc, const std::string& name, std::vector<hsize_t>* dims = nullptr) {
  if (dims) *dims = dims_of(loc, name);
  return pw::h5::read_all<double>(loc, name);
}
inline std::string dataset_attr(hid_t loc, const std::string& dataset, const std::string& name) {
  return attr_string(pw::h5::open_dataset(loc, dataset), name);
}

}  // namespace pw_test
