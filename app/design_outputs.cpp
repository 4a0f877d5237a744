// pipewalker/app/design_outputs.cpp — see app/design_outputs.hpp.
#include "app/design_outputs.hpp"

namespace pw::app {

void SweepDesignEvaluator::evaluate(const Design& design, std::span<double> outputs) {
  if (row_.size() != 1) {
    row_.scenarios = scenarios_.present() ? scenarios_.count() : 0;
    row_.resize(1);
  }
  evaluate_design(design, scenarios_, ws_, row_, 0);
  output_row(row_, 0, outputs);
}

}  // namespace pw::app
