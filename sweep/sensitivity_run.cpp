// pipewalker/sweep/sensitivity_run.cpp — see sweep/sensitivity_run.hpp.
#include "sweep/sensitivity_run.hpp"

#include <chrono>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/model.hpp"
#include "core/speed_limit.hpp"

namespace pw {

SensitivityRun run_sensitivity(const Job& job, const SensitivityRunOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!job.sensitivity.present)
    throw InputError(job.path + ": no [sensitivity] table (expected method, n, seed, bootstrap, output and "
                     "parameters = [{ key = ..., lower = ..., upper = ... }, ...])");
  if (job.sweep.present())
    throw InputError(job.path + ": [sweep]: a sensitivity study makes its own designs from [sensitivity] parameters; "
                     "remove the [sweep] table");
  const PointSet points = sensitivity_points(job.sensitivity);
  const std::size_t n = points.size();
  std::vector<std::int8_t> status(n);
  std::vector<double> V(n);
  const int threads = opt.threads > 0 ? opt.threads : tbb::info::default_concurrency();
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<SpeedWorkspace> workspaces;
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      SpeedWorkspace& ws = workspaces.local();
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const SpeedResult s = max_speed(make_model(design_at(job.design, points, i)), ws, {.margins = false, .explain = false});
        status[i] = static_cast<std::int8_t>(s.status);
        V[i] = s.feasible ? s.V : std::nan("");
      }
    });
  });
  SensitivityRun run;
  run.compute_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.result = analyse_sensitivity(job.sensitivity, points, status, V);
  run.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

}  // namespace pw
