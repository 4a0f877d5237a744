// pipewalker/expr/design_expressions.cpp — see expr/design_expressions.hpp.
#include "expr/design_expressions.hpp"

#include <algorithm>

namespace pw::expr {

DesignExpressions::DesignExpressions(std::vector<std::string> texts, std::vector<std::string> output_names)
    : texts_(std::move(texts)), outputs_(std::move(output_names)) {
  // Each name gets one slot, filled by set(): an output first (outputs shadow nothing: no key is
  // named like one), else a key.
  const Binder bind = [this](std::string_view name) -> const double* {
    if (double* v = scope_->find(name)) return v;
    const auto out = std::find(outputs_.begin(), outputs_.end(), name);
    if (out != outputs_.end()) {
      double* v = scope_->add(name);
      output_slots_.emplace_back(std::size_t(out - outputs_.begin()), v);
      return v;
    }
    if (const ParameterSpec* spec = find_parameter(name)) {
      double* v = scope_->add(name);
      key_slots_.emplace_back(spec, v);
      return v;
    }
    return nullptr;
  };
  for (const auto& t : texts_) {
    expressions_.emplace_back(t, bind);
    const auto& names = expressions_.back().names();
    uses_outputs_.push_back(std::any_of(names.begin(), names.end(), [&](const std::string& n) {
      return std::find(outputs_.begin(), outputs_.end(), n) != outputs_.end();
    }));
  }
}

void DesignExpressions::set(const Design& design, std::span<const double> outputs) {
  for (const auto& [i, slot] : output_slots_) *slot = i < outputs.size() ? outputs[i] : 0.0;
  for (const auto& [spec, slot] : key_slots_) *slot = spec->get(design);
}

}  // namespace pw::expr
