// pipewalker/io/study_header.cpp — see io/study_header.hpp.
#include "io/study_header.hpp"

#include "io/file_attributes.hpp"

#include <cmath>

namespace pw {

namespace {
void put(hid_t g, const char* name, const std::string& v) { h5::set_attr(g, name, v); }
template <class T>
void put(hid_t g, const char* name, T v) {
  h5::set_attr<T>(g, name, v);
}
void get(hid_t g, const char* name, std::string& v) { v = h5::get_attr_string(g, name).value_or(""); }
template <class T>
void get(hid_t g, const char* name, T& v) {
  v = h5::get_attr<T>(g, name).value_or(T{});
}
}  // namespace

void write_study_header(hid_t g, const StudyHeader& h) {
#define PW_X(name, type) put(g, #name, h.name);
  PW_STUDY_ATTRIBUTES(PW_X)
#undef PW_X
  h5::set_attr(g, "output_units", h.output_units);
  h5::set_attr(g, "distributions", join_lines(h.distributions));
  h5::set_attr(g, "notes", join_lines(h.notes));
  if (h.y.empty()) return;
  h5::Handle y = h5::write_dataset<double>(g, "y", {hsize_t(h.y.size())}, h.y.data(), h.output_units,
                                           "the analysed output (attribute output) of each design");
  h5::set_attr<double>(y, "_FillValue", std::nan(""));
  if (h5::exists(g, "/design")) {
    h5::Handle design = h5::open_dataset(g, "/design");
    if (h5::shape(design) == std::vector<hsize_t>{hsize_t(h.y.size())}) h5::attach(y, design, 0);
  }
}

void read_study_header(hid_t g, StudyHeader& h) {
#define PW_X(name, type) get(g, #name, h.name);
  PW_STUDY_ATTRIBUTES(PW_X)
#undef PW_X
  h.output_units = h5::get_attr_string(g, "output_units").value_or("");
  h.distributions = split_lines(h5::get_attr_string(g, "distributions").value_or(""));
  h.notes = split_lines(h5::get_attr_string(g, "notes").value_or(""));
}

}  // namespace pw
