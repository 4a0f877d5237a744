// pipewalker/job/study_output.cpp — see job/study_output.hpp.
#include "job/study_output.hpp"

namespace pw {
namespace {

struct OutputRow {
  std::string_view name, units, text;
};
constexpr OutputRow kOutputs[] = {
#define PW_ROW(NAME, UNITS, TEXT) {NAME, UNITS, TEXT},
    PW_STUDY_OUTPUTS(PW_ROW)
#undef PW_ROW
};

}  // namespace

bool is_study_output(std::string_view name) {
  for (const auto& o : kOutputs)
    if (o.name == name) return true;
  return false;
}

std::string study_output_list() {
  std::string s;
  for (const auto& o : kOutputs) s += (s.empty() ? "\"" : ", \"") + std::string(o.name) + "\"";
  return s;
}

std::string_view study_output_units(std::string_view name) {
  for (const auto& o : kOutputs)
    if (o.name == name) return o.units;
  return "1";
}

std::string_view study_output_text(std::string_view name) {
  for (const auto& o : kOutputs)
    if (o.name == name) return o.text;
  return "";
}

}  // namespace pw
