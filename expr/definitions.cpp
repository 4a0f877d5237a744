// pipewalker/expr/definitions.cpp — see expr/definitions.hpp.
#include "expr/definitions.hpp"

#include <cstdio>
#include <vector>

#include "core/parameters.hpp"
#include "expr/expression.hpp"
#include "job/input_error.hpp"

namespace pw {
namespace {

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// One derived key compiled for this thread: its expression over copies of the keys it uses.
struct Compiled {
  std::string key, text;
  const ParameterSpec* target = nullptr;
  std::vector<const ParameterSpec*> used;  // (u) the keys read, into values
  std::vector<double> values;              // (u) their values, read before each evaluation
  expr::Expression expression;
};

struct ThreadDefinitions {
  std::vector<Compiled> compiled;

  bool matches(const DefineSpec& d) const {
    if (d.derived.size() != compiled.size()) return false;
    for (std::size_t i = 0; i < compiled.size(); ++i)
      if (compiled[i].key != d.derived[i].key || compiled[i].text != d.derived[i].expression) return false;
    return true;
  }

  void compile(const DefineSpec& d) {
    compiled.clear();
    compiled.reserve(d.derived.size());  // values' addresses must not move
    for (const auto& def : d.derived) {
      Compiled& c = compiled.emplace_back();
      c.key = def.key;
      c.text = def.expression;
      c.target = find_parameter(def.key);
      if (!c.target) throw InputError(def.where + ": " + def.key + ": unknown key");
      const std::vector<std::string> names = expr::names_in(def.expression);
      c.values.assign(names.size(), 0.0);
      for (const auto& n : names) {
        const ParameterSpec* s = find_parameter(n);
        if (!s) throw InputError(def.where + ": " + def.key + " = \"" + def.expression + "\": unknown key '" + n + "'");
        c.used.push_back(s);
      }
      c.expression = expr::Expression(def.expression, [&](std::string_view n) -> const double* {
        for (std::size_t k = 0; k < names.size(); ++k)
          if (names[k] == n) return &c.values[k];
        return nullptr;
      });
    }
  }
};

}  // namespace

std::optional<std::string> apply_definitions(const DefineSpec& define, Design& design) {
  if (define.derived.empty()) return std::nullopt;
  thread_local ThreadDefinitions t;
  if (!t.matches(define)) t.compile(define);
  for (std::size_t i = 0; i < t.compiled.size(); ++i) {
    Compiled& c = t.compiled[i];
    for (std::size_t k = 0; k < c.used.size(); ++k) c.values[k] = c.used[k]->get(design);
    const double v = c.expression.eval();
    if (auto why = check_value(*c.target, v))
      return c.key + " = " + c.text + " = " + number(v) + " (" + define.derived[i].where + "): " + *why;
    c.target->set(design, v);
  }
  return std::nullopt;
}

void apply_definitions_or_throw(const DefineSpec& define, Design& design) {
  if (auto why = apply_definitions(define, design)) throw InputError(*why);
}

}  // namespace pw
