// pipewalker/sweep/study_output.cpp — see sweep/study_output.hpp.
#include "sweep/study_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/speed_limit.hpp"
#include "expr/design_expressions.hpp"
#include "job/input_error.hpp"
#include "job/study_output.hpp"

namespace pw {

bool walks(std::int8_t status, double V) {
  const auto s = static_cast<SpeedStatus>(status);
  return (s == SpeedStatus::Feasible || s == SpeedStatus::Capped) && std::isfinite(V) && V > 0;
}

struct StudyOutput::Compiled {
  expr::DesignExpressions expressions;
  bool keys = false;                // names a key
  mutable std::vector<double> row;  // (outputs) of the design evaluated
};

StudyOutput::StudyOutput(std::string name) : name_(std::move(name)) {
  if (name_ == "V_exact") kind_ = Kind::VExact;
  else if (name_ == "V") kind_ = Kind::V;
  else if (name_ == "V_feasible") kind_ = Kind::VFeasible;
  else if (name_ == "V_exact_feasible") kind_ = Kind::VExactFeasible;
  else if (name_ == "feasible") kind_ = Kind::Feasible;
  else {
    kind_ = Kind::Expression;
    expression_ = std::make_unique<Compiled>();
    try {
      expression_->expressions = expr::DesignExpressions({name_}, design_output_names());
    } catch (const std::exception& e) {
      throw InputError("output \"" + name_ + "\": expected one of " + study_output_list() +
                       " or an expression of outputs and keys (" + e.what() + ")");
    }
    const auto& outputs = design_output_names();
    for (const auto& n : expr::names_in(name_))
      if (std::find(outputs.begin(), outputs.end(), n) == outputs.end()) expression_->keys = true;
    expression_->row.resize(outputs.size());
  }
}

StudyOutput::StudyOutput(StudyOutput&&) noexcept = default;
StudyOutput::~StudyOutput() = default;

std::string_view StudyOutput::units() const { return kind_ == Kind::Expression ? "1" : study_output_units(name_); }

bool StudyOutput::needs_design() const { return kind_ == Kind::Expression && expression_->keys; }

double StudyOutput::value(const SweepColumns& c, std::size_t row, const Design& design) const {
  if (kind_ != Kind::Expression) return value(c.status[row], c.V[row], c.V_exact[row]);
  output_row(c, row, expression_->row);
  expression_->expressions.set(design, expression_->row);
  const double v = expression_->expressions.value(0);
  return std::isfinite(v) ? v : std::nan("");
}

double StudyOutput::value(std::int8_t status, double V, double V_exact) const {
  const bool w = walks(status, V);
  switch (kind_) {
    case Kind::VExact: return w ? V_exact : 0.0;
    case Kind::V: return w ? V : 0.0;
    case Kind::VFeasible: return w ? V : std::nan("");
    case Kind::VExactFeasible: return w ? V_exact : std::nan("");
    case Kind::Feasible: return w ? 1.0 : 0.0;
    case Kind::Expression: break;  // needs the whole row: value(c, row, design)
  }
  return std::nan("");
}

std::string rounding_note(const StudyOutput& output, std::span<const double> y, double step) {
  if (!output.rounded() || !(step > 0)) return "";
  std::vector<double> v;
  for (double x : y)
    if (std::isfinite(x)) v.push_back(x);
  if (v.size() < 2) return "";
  double m = 0;
  for (double x : v) m += x;
  m /= double(v.size());
  double var = 0;
  for (double x : v) var += (x - m) * (x - m);
  var /= double(v.size());
  if (!(step * step / 12 > 0.05 * var)) return "";
  std::sort(v.begin(), v.end());
  const auto distinct = std::size_t(std::unique(v.begin(), v.end()) - v.begin());
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "%s takes only %zu distinct values here (sd %.3g m/s against its rounding step solver.dv = %.3g m/s): "
                "its variance is at the level of rounding; analyse output = \"V_exact\"%s instead",
                output.name().c_str(), distinct, std::sqrt(var), step,
                output.name() == "V_feasible" ? " or \"V_exact_feasible\"" : "");
  return buf;
}

}  // namespace pw
