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
#include "job/define_spec.hpp"
#include "job/input_error.hpp"
#include "job/optimize_spec.hpp"
#include "job/output_spec.hpp"
#include "job/pareto_spec.hpp"
#include "job/scenario_spec.hpp"
#include "job/sensitivity_spec.hpp"
#include "job/sweep_spec.hpp"
#include "job/uncertainty_spec.hpp"

namespace pw {

// The study a run computes: a job may describe several ([sweep], [sensitivity], [uncertainty]),
// each run by its command. Set by the command, not by the job file; part of the fingerprint
// (job/fingerprint.hpp), so the chunks and files of one study are never taken for another's.
enum class Study { Sweep, Sensitivity, Uncertainty };
PW_ENUM_WORDS(Study, "sweep", "sensitivity", "uncertainty");

struct Job {
  std::string path;                    // as given
  std::string text;                    // the job file's full text (stored in outputs)
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order (also stored)
  std::string title;                   // free text naming the job
  Design design;                       // with overrides applied and [define] evaluated
  DefineSpec define;                   // [define]: user variables, derived keys
  SweepSpec sweep;
  OutputSpec output;
  OptimizeSpec optimize;
  SensitivitySpec sensitivity;
  UncertaintySpec uncertainty;
  Study study = Study::Sweep;          // what a run of this job computes (see Study)
  ParetoSpec pareto;
  ScenarioSpec scenarios;  // [scenarios]: the conditions every design is evaluated in
};

// For a run of the job's study (job.study): refuses (InputError) a --set of a key it varies (a
// [sweep] axis, zipped or sampled axis or points column; a [sensitivity] or [uncertainty]
// parameter), whose value every design takes from the study instead.
void refuse_overrides_of_axes(const Job& job);

}  // namespace pw
