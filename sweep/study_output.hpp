// pipewalker/sweep/study_output.hpp — the number a sampled study ([sensitivity], [uncertainty])
// analyses of each design, from the design's results: the one function from a design's results
// to the analysed output (job/study_output.hpp names the outputs).
//
// A design "walks" when its status is feasible or capped with V > 0; one that cannot walk
// (infeasible, at rest) has no speed: V and V_exact count it 0, V_feasible and V_exact_feasible
// leave it out (NaN), feasible is 1 for a walking design and 0 otherwise.
//
// Where the expression layer plugs in: an output that is an expression over outputs and keys
// ([define], the design questions' objectives) becomes another kind here, compiled once by the
// constructor from its name and evaluated by value() from the design's results (and, for keys,
// the design's values: the study's PointSet row `row`).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "io/sweep_fields.hpp"

namespace pw {

// Whether a design with this status and V walks (feasible or capped, V finite and > 0).
bool walks(std::int8_t status, double V);

class StudyOutput {
 public:
  // Throws InputError for a name that is not one of job/study_output.hpp's.
  explicit StudyOutput(std::string name);
  const std::string& name() const { return name_; }
  std::string_view units() const;
  // The analysed value of design `row` of `c` (NaN: left out of the analysis).
  double value(const SweepColumns& c, std::size_t row) const { return value(c.status[row], c.V[row], c.V_exact[row]); }
  double value(std::int8_t status, double V, double V_exact) const;
  // Whether the output is V rounded down to solver.dv (V, V_feasible): its variance is then at
  // the level of rounding when V_exact varies by less than a few dv.
  bool rounded() const { return kind_ == Kind::V || kind_ == Kind::VFeasible; }

 private:
  enum class Kind { VExact, V, VFeasible, VExactFeasible, Feasible };
  std::string name_;
  Kind kind_ = Kind::VExact;
};

// When `output` is rounded (V) and its values y (NaN left out) vary mostly by rounding (their sd
// below 1.3 steps: rounding's variance step^2 / 12 over 5 % of theirs): "V takes only 3
// distinct values here (sd ... against its rounding step ...): ... analyse output = "V_exact"";
// "" otherwise. `step`: solver.dv (the largest, when the designs vary it).
std::string rounding_note(const StudyOutput& output, std::span<const double> y, double step);

}  // namespace pw
