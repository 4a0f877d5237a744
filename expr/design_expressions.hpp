// pipewalker/expr/design_expressions.hpp — expressions over a design's outputs and keys: the
// objectives and constraints of [optimize] and [pareto] (and any other question put to a design).
//
// A name is an output (one of the names given: the per-design fields of a sweep, V, V_exact,
// feasible, status, ...) or a key (core/parameters.hpp's numeric parameters, define.* included),
// read from the design after its derived keys. Compiled once, bound by pointer, evaluated many
// times; not thread-safe (muParser): one DesignExpressions per thread (clone()).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/design.hpp"
#include "core/parameters.hpp"
#include "expr/expression.hpp"

namespace pw::expr {

class DesignExpressions {
 public:
  DesignExpressions() = default;
  // Compiles every text; throws ExprError naming the text and an unknown name.
  DesignExpressions(std::vector<std::string> texts, std::vector<std::string> output_names);
  DesignExpressions(DesignExpressions&&) noexcept = default;
  DesignExpressions& operator=(DesignExpressions&&) noexcept = default;

  // The same expressions for another thread.
  DesignExpressions clone() const { return DesignExpressions(texts_, outputs_); }

  // Binds a design (its keys) and its outputs (one per output name, in their order).
  void set(const Design& design, std::span<const double> outputs);
  // Expression k at the values set last.
  double value(std::size_t k) const { return expressions_[k].eval(); }
  std::size_t size() const { return expressions_.size(); }
  const std::string& text(std::size_t k) const { return texts_[k]; }
  // Whether expression k names an output (else it depends on keys alone).
  bool uses_outputs(std::size_t k) const { return uses_outputs_[k]; }
  const std::vector<std::string>& output_names() const { return outputs_; }

 private:
  std::vector<std::string> texts_, outputs_;
  std::unique_ptr<Scope> scope_ = std::make_unique<Scope>();  // values at stable addresses
  std::vector<std::pair<std::size_t, double*>> output_slots_;                 // (output index, slot)
  std::vector<std::pair<const ParameterSpec*, double*>> key_slots_;          // (key, slot)
  std::vector<Expression> expressions_;
  std::vector<bool> uses_outputs_;
};

}  // namespace pw::expr
