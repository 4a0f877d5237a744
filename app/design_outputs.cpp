// pipewalker/app/design_outputs.cpp — see app/design_outputs.hpp.
#include "app/design_outputs.hpp"

#include <cmath>

namespace pw::app {

const std::vector<std::string>& design_output_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& f : design_fields()) n.emplace_back(f.name);
    return n;
  }();
  return names;
}

void output_row(const SweepColumns& c, std::size_t i, std::span<double> out) {
  std::size_t k = 0;
  const auto fields = design_fields();
#define PW_X(name, ...)                                                                      \
  {                                                                                          \
    double v = static_cast<double>(c.name[i]);                                              \
    if (fields[k].domain == FieldDomain::Speed && std::isnan(v)) v = 0.0; /* cannot walk */ \
    out[k++] = v;                                                                            \
  }
  PW_DESIGN_FIELDS(PW_X)
#undef PW_X
}

void SweepDesignEvaluator::evaluate(const Design& design, std::span<double> outputs) {
  if (row_.size() != 1) {
    row_.scenarios = scenarios_.present() ? scenarios_.count() : 0;
    row_.resize(1);
  }
  evaluate_design(design, scenarios_, ws_, row_, 0);
  output_row(row_, 0, outputs);
}

}  // namespace pw::app
