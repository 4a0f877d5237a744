// pipewalker/sweep/open_rows.cpp — the steps of the stored rows before a chunk, computed again for
// a resume: the rows of each trajectory array's open HDF5 chunk, which chunk files do not keep.
#include "sweep/run_stages.hpp"

#include <algorithm>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "sweep/scenarios.hpp"

namespace pw::sweep_run {

StackedSteps steps_before(std::uint64_t c_end, std::uint64_t k, std::uint64_t k_steps, const ChunkSource& src,
                          const DesignSet& set, const Job& job) {
  if (k_steps > k) throw std::logic_error("more step rows than rows before a chunk");
  // The last k stored designs before chunk c_end, latest first: each one's V and worst scenario
  // from its chunk's verified rows.
  struct Stored {
    std::uint64_t design;
    double V;
    std::size_t scenario;
  };
  std::vector<Stored> rows;
  SweepColumns columns;
  for (std::uint64_t c = c_end; c-- > 0 && rows.size() < k;) {
    const ChunkSource::Where& w = src.where.at(c);  // every chunk before c_end is in src
    const ChunkSource::File& f = src.files[w.file];
    const std::uint64_t b = src.plan.begin(c), e = src.plan.end(c);
    const auto lo = std::lower_bound(f.step_design.begin(), f.step_design.end(), b);
    auto hi = std::lower_bound(f.step_design.begin(), f.step_design.end(), e);
    if (lo == hi) continue;
    PartialReader reader(f.path);
    reader.read_rows(w.row, e - b, b, columns);
    while (hi != lo && rows.size() < k) {
      const std::uint64_t d = *--hi;
      const std::size_t i = std::size_t(d - b);
      rows.push_back({d, columns.V[i], std::size_t(columns.worst_scenario[i])});
    }
  }
  if (rows.size() != k)
    throw std::logic_error("the chunks before " + std::to_string(c_end) + " hold fewer than " + std::to_string(k) + " steps");
  std::reverse(rows.begin(), rows.end());
  // Each step as evaluate_chunk stored it: in its worst scenario, from the tables at its V (the
  // last k_steps rows; the step rows of the others stay unset, never read, never touched).
  StackedSteps steps;
  steps.resize(rows.size(), job.design.solver.samples + 1);
  const ScenarioSet scenarios = scenario_set(job);
  tbb::enumerable_thread_specific<SpeedWorkspace> workspaces;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows.size(), 8), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t j = r.begin(); j != r.end(); ++j) {
      const Model model = make_model(scenarios.apply(set.design_at(rows[j].design), rows[j].scenario));
      steps.set_row(j, rows[j].design, model, rows[j].V);
      if (j + k_steps >= rows.size()) scaled_step(model, rows[j].V, steps.row(j), workspaces.local());
    }
  });
  return steps;
}

}  // namespace pw::sweep_run
