// pipewalker/job/job.hpp — the job's description: one design and the studies to run on it.
//
// The job layer says what a study is, apart from any file: the design (core/design.hpp, with
// defaults, --set and the file's values applied) and the study tables ([sweep], [output],
// [optimize], [sensitivity], [scenarios], ...). io/ reads a job file into it (io/job.hpp) and writes it into
// outputs; sweep/, optim/ and app/ take it as given. Plain data: no parsing, no I/O.
#pragma once

#include <string>
#include <vector>

#include "core/design.hpp"
#include "job/input_error.hpp"
#include "job/optimize_spec.hpp"
#include "job/output_spec.hpp"
#include "job/scenario_spec.hpp"
#include "job/sensitivity_spec.hpp"
#include "job/sweep_spec.hpp"

namespace pw {

struct Job {
  std::string path;                    // as given
  std::string text;                    // the job file's full text (stored in outputs)
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order (also stored)
  std::string title;                   // free text naming the job
  Design design;                       // with overrides applied
  SweepSpec sweep;
  OutputSpec output;
  OptimizeSpec optimize;
  SensitivitySpec sensitivity;
  ScenarioSpec scenarios;  // [scenarios]: the conditions every design is evaluated in
};

// For a sweep: refuses (InputError) a --set of a key the job's [sweep] varies (an axis, a zipped
// or sampled axis, a points column), whose value every design takes from the sweep instead.
void refuse_overrides_of_axes(const Job& job);

}  // namespace pw
