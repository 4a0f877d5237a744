// pipewalker/sweep/study_analysis.cpp — see sweep/study_analysis.hpp.
#include "sweep/study_analysis.hpp"

#include <algorithm>
#include <vector>

#include "io/sensitivity_file.hpp"
#include "io/uncertainty_file.hpp"
#include "sweep/sensitivity_study.hpp"
#include "sweep/sensitivity_table.hpp"
#include "sweep/study_output.hpp"
#include "sweep/uncertainty_study.hpp"
#include "sweep/uncertainty_table.hpp"

namespace pw {
namespace {

// The step a rounded output is a multiple of: solver.dv, the largest when the designs vary it.
double rounding_step(const Job& job, const PointSet& points) {
  double dv = job.design.solver.dv;
  for (std::size_t k = 0; k < points.rank(); ++k)
    if (points.keys[k] == "solver.dv")
      for (std::uint64_t i = 0; i < points.size(); ++i) dv = std::max(dv, points.value(i, k));
  return dv;
}

// Every design's analysed output and whether it walks, in design order.
class Collected : public StudyAnalysis {
 public:
  Collected(const Job& job, const PointDesignSet& set, const std::string& output)
      : job_(job), set_(set), points_(set.points()), output_(output) {
    y_.reserve(points_.size());
    walk_.reserve(points_.size());
  }
  void add(std::uint64_t begin, const SweepColumns& c) override {
    if (begin != y_.size()) throw std::logic_error("study analysis: chunks out of order");
    for (std::size_t i = 0; i < c.size(); ++i) {
      y_.push_back(output_.needs_design() ? output_.value(c, i, set_.design_at(begin + i)) : output_.value(c, i));
      walk_.push_back(walks(c.status[i], c.V[i]) ? 1 : 0);
    }
  }

 protected:
  const Job& job_;
  const PointDesignSet& set_;
  const PointSet& points_;
  const StudyOutput output_;
  std::vector<double> y_;           // (design)
  std::vector<std::uint8_t> walk_;  // (design)
};

class SensitivityAnalysis final : public Collected {
 public:
  SensitivityAnalysis(const Job& job, const PointDesignSet& set) : Collected(job, set, job.sensitivity.output) {}
  std::string write(hid_t file) override {
    try {
      std::uint64_t walking = 0;
      for (std::uint8_t w : walk_) walking += w;
      const SensitivityResult r = analyse_sensitivity(job_.sensitivity, points_, y_, walking, rounding_step(job_, points_));
      SensitivityTable t = to_table(job_.sensitivity, r);
      t.y = std::move(y_);  // every design's output, written with the indices
      write_sensitivity_group(file, t);
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }
};

class UncertaintyAnalysis final : public Collected {
 public:
  UncertaintyAnalysis(const Job& job, const PointDesignSet& set) : Collected(job, set, job.uncertainty.output) {}
  std::string write(hid_t file) override {
    try {
      const UncertaintyResult r = analyse_uncertainty(job_.uncertainty, points_, y_, walk_, rounding_step(job_, points_));
      UncertaintyTable t = to_table(r);
      t.y = std::move(y_);  // every design's output, written with the statistics
      write_uncertainty_group(file, t);
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }
};

}  // namespace

std::unique_ptr<StudyAnalysis> make_study_analysis(const Job& job, const DesignSet& set) {
  const auto* points = dynamic_cast<const PointDesignSet*>(&set);
  switch (job.study) {
    case Study::Sweep: return nullptr;
    case Study::Sensitivity:
      if (points) return std::make_unique<SensitivityAnalysis>(job, *points);
      break;
    case Study::Uncertainty:
      if (points) return std::make_unique<UncertaintyAnalysis>(job, *points);
      break;
  }
  throw std::logic_error("study analysis: the study's designs are not a point set");
}

}  // namespace pw
