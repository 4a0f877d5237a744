// pipewalker/app/design_outputs.hpp — a design's evaluation as named outputs, for objectives and
// constraints (optim/goal.hpp, expr/design_expressions.hpp): the per-design fields a sweep stores
// (io/sweep_fields.hpp: PW_DESIGN_FIELDS, so a field added there is an output here too), computed
// by the sweep's own per-design entry point, sweep/evaluate.hpp's evaluate_design (one design) and
// evaluate_design_list (a population, on TBB).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "io/sweep_fields.hpp"
#include "optim/goal.hpp"
#include "sweep/evaluate.hpp"

namespace pw::app {

// The output names and a row as outputs: design_output_names, output_row (io/sweep_fields.hpp).

// The sweep's evaluation of one design (in every scenario of `scenarios`: V, V_exact and the
// binding limit the worst scenario's, V_exact_mean beside them), as a goal's evaluator.
class SweepDesignEvaluator final : public optim::DesignEvaluator {
 public:
  explicit SweepDesignEvaluator(ScenarioSet scenarios = {}) : scenarios_(std::move(scenarios)) {}
  const std::vector<std::string>& output_names() const override { return design_output_names(); }
  void evaluate(const Design& design, std::span<double> outputs) override;
  std::unique_ptr<optim::DesignEvaluator> clone() const override {
    return std::make_unique<SweepDesignEvaluator>(scenarios_);
  }

 private:
  ScenarioSet scenarios_;
  SpeedWorkspace ws_;
  SweepColumns row_;
};

}  // namespace pw::app
