#include "optim/refine.hpp"

#include <tbb/parallel_for.h>

#include <chrono>
#include <stdexcept>

namespace pw::optim {

long Refinement::evaluations() const {
  long n = 0;
  for (const auto& s : starts) n += s.summary.evaluations;
  return n;
}

Refinement refine(const std::vector<Variable>& variables, const std::vector<Start>& starts,
                  const Options& options, const DefineSpec& define, std::shared_ptr<const GoalSpec> goal,
                  const DesignSpeed& speed) {
  if (auto why = options.invalid()) throw std::invalid_argument("optimiser options: " + *why);
  if (starts.empty()) throw std::invalid_argument("no starts to refine");
  for (const auto& s : starts)
    if (s.x.size() != variables.size())
      throw std::invalid_argument(s.origin + " has " + std::to_string(s.x.size()) + " values for " +
                                  std::to_string(variables.size()) + " variables");
  (void)make_speed_objective(starts.front().base, variables, define, goal);  // validate the variables once

  const auto t0 = std::chrono::steady_clock::now();
  Refinement out;
  out.starts.resize(starts.size());
  tbb::parallel_for(std::size_t(0), starts.size(), [&](std::size_t i) {
    SpeedObjective obj = make_speed_objective(starts[i].base, variables, define, goal);
    obj.speed = speed;
    SpeedProblem problem(obj);
    StartOutcome& r = out.starts[i];
    r.summary = maximize(problem, starts[i].x, options);
    if (r.summary.ok) {
      r.start_result = evaluate(obj, r.summary.x0);
      r.end_result = evaluate(obj, r.summary.x);
      r.end_design = design_at(obj, r.summary.x);
    }
    r.speed_evaluations = evaluations(obj);
  });
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (std::size_t i = 0; i < out.starts.size(); ++i) {
    const auto& s = out.starts[i].summary;
    if (!s.ok) continue;
    const Summary* b = out.best < 0 ? nullptr : &out.starts[std::size_t(out.best)].summary;
    const bool better = !b || (s.feasible && !b->feasible) ||
                        (s.feasible == b->feasible && (s.feasible ? s.value > b->value : s.violation < b->violation));
    if (better) out.best = int(i);
  }
  return out;
}

}  // namespace pw::optim
