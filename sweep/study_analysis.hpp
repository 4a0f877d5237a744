// pipewalker/sweep/study_analysis.hpp — what a sampled study computes from all its designs'
// results once they are in: the indices of a [sensitivity] study (the /sensitivity group), the
// estimates of an [uncertainty] study (/uncertainty). The one hook of a run's assembly and of
// `pipewalker merge` (sweep/assemble.cpp): both hand it every chunk's columns in design order,
// then let it write its group into the final file.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "io/hdf5.hpp"
#include "io/sweep_fields.hpp"
#include "job/job.hpp"
#include "sweep/design_set.hpp"

namespace pw {

class StudyAnalysis {
 public:
  virtual ~StudyAnalysis() = default;
  // The results of designs [begin, begin + c.size()), handed over in design order.
  virtual void add(std::uint64_t begin, const SweepColumns& c) = 0;
  // Computes the analysis and writes its group into the file `file`. Returns "" or why it could
  // not be computed (an output without variance, ...): the file is then not written at all.
  virtual std::string write(hid_t file) = 0;
};

// The analysis of the job's study (job.study) over `set` (which must outlive it), or nullptr for
// a plain sweep. Throws InputError for an output it cannot analyse.
std::unique_ptr<StudyAnalysis> make_study_analysis(const Job& job, const DesignSet& set);

}  // namespace pw
