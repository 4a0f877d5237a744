// pipewalker/io/study_header.cpp — see io/study_header.hpp.
#include "io/study_header.hpp"

#include "io/file_attributes.hpp"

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
  h5::set_attr(g, "distributions", join_lines(h.distributions));
  h5::set_attr(g, "notes", join_lines(h.notes));
}

void read_study_header(hid_t g, StudyHeader& h) {
#define PW_X(name, type) get(g, #name, h.name);
  PW_STUDY_ATTRIBUTES(PW_X)
#undef PW_X
  h.distributions = split_lines(h5::get_attr_string(g, "distributions").value_or(""));
  h.notes = split_lines(h5::get_attr_string(g, "notes").value_or(""));
}

}  // namespace pw
