// pipewalker/sweep/study_output.hpp — the number a sampled study ([sensitivity], [uncertainty])
// analyses of each design, from the design's results: the one function from a design's results
// to the analysed output (job/study_output.hpp names the outputs).
//
// A design "walks" when its status is feasible or capped with V > 0; one that cannot walk
// (infeasible, at rest) has no speed: V and V_exact count it 0, V_feasible and V_exact_feasible
// leave it out (NaN), feasible is 1 for a walking design and 0 otherwise.
//
// An output that is an expression over outputs and keys (as [optimize]'s objective: the design's
// fields of io/sweep_fields.hpp, V and V_exact of a design that cannot walk counting 0, and its
// keys, [define]'s included) is compiled once by the constructor (expr/design_expressions.hpp)
// and evaluated by value() from the design's results and the design itself; a value that is not a
// number is left out. Not thread-safe (muParser): one StudyOutput per thread.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include <memory>

#include "core/design.hpp"
#include "io/sweep_fields.hpp"

namespace pw {

// Whether a design with this status and V walks (feasible or capped, V finite and > 0).
bool walks(std::int8_t status, double V);

class StudyOutput {
 public:
  // Throws InputError for a name that is neither one of job/study_output.hpp's nor an expression
  // of outputs and keys.
  explicit StudyOutput(std::string name);
  StudyOutput(StudyOutput&&) noexcept;
  ~StudyOutput();
  const std::string& name() const { return name_; }
  std::string_view units() const;
  // Whether value() needs the design (an expression naming a key).
  bool needs_design() const;
  // The analysed value of design `row` of `c`, `design` its values (NaN: left out of the analysis).
  double value(const SweepColumns& c, std::size_t row, const Design& design = {}) const;
  // The value of one of the named outputs from a design's status, V and V_exact.
  double value(std::int8_t status, double V, double V_exact) const;
  // Whether the output is V rounded down to solver.dv (V, V_feasible): its variance is then at
  // the level of rounding when V_exact varies by less than a few dv.
  bool rounded() const { return kind_ == Kind::V || kind_ == Kind::VFeasible; }

 private:
  enum class Kind { VExact, V, VFeasible, VExactFeasible, Feasible, Expression };
  struct Compiled;
  std::string name_;
  Kind kind_ = Kind::VExact;
  std::unique_ptr<Compiled> expression_;  // Kind::Expression
};

// When `output` is rounded (V) and its values y (NaN left out) vary mostly by rounding (their sd
// below 1.3 steps: rounding's variance step^2 / 12 over 5 % of theirs): "V takes only 3
// distinct values here (sd ... against its rounding step ...): ... analyse output = "V_exact"";
// "" otherwise. `step`: solver.dv (the largest, when the designs vary it).
std::string rounding_note(const StudyOutput& output, std::span<const double> y, double step);

}  // namespace pw
