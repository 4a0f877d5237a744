// pipewalker/expr/expression.hpp — arithmetic expressions over named numbers (muParser), the one
// expression unit every layer above uses: [define]'s derived keys, [optimize]'s and [pareto]'s
// objectives and constraints.
//
// An Expression is compiled once against a binder that gives each name the address of its value;
// eval() then reads those addresses: no lookup per evaluation. muParser's parser is not
// thread-safe, so an Expression belongs to one thread: build one per thread (Expression::rebind
// compiles the same text against another thread's values).
//
// Names are job keys with their dots and brackets ("robot.l1", "gait.x2[1]", "define.motor",
// "V_exact"); muParser's functions (sin, sqrt, min, max, abs, ...), operators (+ - * / ^, the
// comparisons, && ||, ?:) and constants (_pi, _e) are available.
#pragma once

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace pw::expr {

// A syntax error or an unknown name: what is wrong, and where in the text (0-based; -1 none).
struct ExprError : std::runtime_error {
  ExprError(const std::string& what, int position_) : std::runtime_error(what), position(position_) {}
  int position;
};

// The names `text` uses, in order of first appearance; throws ExprError for a syntax error.
std::vector<std::string> names_in(std::string_view text);

// Gives the address of a name's value, or nullptr for a name it does not know.
using Binder = std::function<const double*(std::string_view name)>;

class Expression {
 public:
  Expression();
  // Compiles `text`; throws ExprError for a syntax error or a name `bind` does not know
  // ("unknown name 'robot.l3'").
  Expression(std::string text, const Binder& bind);
  Expression(Expression&&) noexcept;
  Expression& operator=(Expression&&) noexcept;
  ~Expression();

  // The value with the bound values as they are now (NaN propagates).
  double eval() const;

  const std::string& text() const { return text_; }
  const std::vector<std::string>& names() const { return names_; }  // in order of first use

  // The same text compiled against another binder (another thread's values).
  Expression rebind(const Binder& bind) const { return Expression(text_, bind); }

 private:
  struct Impl;
  std::string text_;
  std::vector<std::string> names_;
  std::unique_ptr<Impl> impl_;
};

// Named values at stable addresses: what a Binder hands out (a deque never moves its elements).
class Scope {
 public:
  // The value named `name`, added (0) if new.
  double* add(std::string_view name);
  // nullptr when absent.
  double* find(std::string_view name);
  const double* find(std::string_view name) const;
  std::size_t size() const { return names_.size(); }
  Binder binder() const {
    return [this](std::string_view n) { return find(n); };
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::unique_ptr<double>> values_;
};

}  // namespace pw::expr
