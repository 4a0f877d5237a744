// pipewalker/app/simulate.hpp — `simulate`: one step of a job's design at a given speed.
#pragma once

#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/step.hpp"
#include "io/job.hpp"

namespace pw::app {

// One step of the job's design at `speed` > 0 (with [scenarios]: in its worst scenario, said in a
// warning). Throws InputError for a bad speed or a step that leaves the reach; an infeasible gait
// or a broken drive limit are warnings.
struct SimulateRun {
  Model model;
  StepTrajectory step;
  std::vector<std::string> warnings;  // without the "pipewalker: warning: " prefix
};
SimulateRun simulate_job(const Job& job, double speed);
// The check of `speed` alone (InputError "--speed: expected a positive, finite speed ...").
void check_simulate_speed(double speed);

}  // namespace pw::app
