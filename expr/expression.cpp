// pipewalker/expr/expression.cpp — see expr/expression.hpp.
#include "expr/expression.hpp"

#include <algorithm>
#include <map>

#include <muParser.h>

namespace pw::expr {
namespace {

// Names are job keys: letters, digits, '_', '.', and '[k]' for an array element.
constexpr const char* kNameChars = "0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ.[]";

// Collects every name the parser meets (each given a dummy value), in order of first use.
struct Collector {
  std::vector<std::string> order;
  std::map<std::string, double> values;
};
double* collect(const char* name, void* data) {
  auto* c = static_cast<Collector*>(data);
  auto [it, inserted] = c->values.emplace(name, 1.0);
  if (inserted) c->order.emplace_back(name);
  return &it->second;
}

ExprError error_of(const mu::Parser::exception_type& e, std::string_view text) {
  std::string msg = e.GetMsg();
  if (msg.size() > 1 && msg.back() == '.') msg.resize(msg.size() - 1);
  const int pos = e.GetPos();
  std::string what = "'";  // appended piece by piece: GCC 12's -Wrestrict false positive (bug 105329) on a + chain
  what.append(text).append("': ").append(msg);
  return ExprError(what, pos);
}

// The names in `text`, in order of first appearance (muParser's own map is sorted). A name's
// first appearance is found by scanning for it as a whole token.
std::vector<std::string> names_of(const std::string& text, mu::Parser& p, Collector& c) {
  p.DefineNameChars(kNameChars);
  p.SetVarFactory(collect, &c);
  p.SetExpr(text);
  p.Eval();  // resolves every name (muParser compiles lazily)
  std::vector<std::string> names = c.order;
  auto first = [&](const std::string& n) {
    for (std::size_t at = text.find(n); at != std::string::npos; at = text.find(n, at + 1)) {
      const auto is_name = [](char ch) { return std::string_view(kNameChars).find(ch) != std::string_view::npos; };
      const bool starts = at == 0 || !is_name(text[at - 1]);
      const bool ends = at + n.size() == text.size() || !is_name(text[at + n.size()]);
      if (starts && ends) return at;
    }
    return text.size();
  };
  std::stable_sort(names.begin(), names.end(), [&](const auto& a, const auto& b) { return first(a) < first(b); });
  return names;
}

}  // namespace

struct Expression::Impl {
  mu::Parser parser;
};

std::vector<std::string> names_in(std::string_view text) {
  try {
    mu::Parser p;
    Collector c;
    return names_of(std::string(text), p, c);
  } catch (const mu::Parser::exception_type& e) {
    throw error_of(e, text);
  }
}

Expression::Expression() = default;
Expression::Expression(Expression&&) noexcept = default;
Expression& Expression::operator=(Expression&&) noexcept = default;
Expression::~Expression() = default;

Expression::Expression(std::string text, const Binder& bind) : text_(std::move(text)) {
  names_ = names_in(text_);
  impl_ = std::make_unique<Impl>();
  try {
    mu::Parser& p = impl_->parser;
    p.DefineNameChars(kNameChars);
    for (const auto& n : names_) {
      const double* v = bind(n);
      if (!v) throw ExprError("'" + text_ + "': unknown name '" + n + "'", int(text_.find(n)));
      p.DefineVar(n, const_cast<double*>(v));  // muParser only reads it
    }
    p.SetExpr(text_);
    p.Eval();  // compile now: errors here, not at the first evaluation
  } catch (const mu::Parser::exception_type& e) {
    throw error_of(e, text_);
  }
}

double Expression::eval() const {
  if (!impl_) return 0.0;
  try {
    return impl_->parser.Eval();
  } catch (const mu::Parser::exception_type&) {
    return std::numeric_limits<double>::quiet_NaN();  // compiled already: only a runtime domain problem
  }
}

double* Scope::add(std::string_view name) {
  if (double* v = find(name)) return v;
  names_.emplace_back(name);
  values_.push_back(std::make_unique<double>(0.0));
  return values_.back().get();
}

double* Scope::find(std::string_view name) {
  for (std::size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return values_[i].get();
  return nullptr;
}
const double* Scope::find(std::string_view name) const { return const_cast<Scope*>(this)->find(name); }

}  // namespace pw::expr
