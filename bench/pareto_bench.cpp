// pareto's own work against its evaluations: `pipewalker pareto` on the trade-off front of
// configs/questions/motor-tradeoff.toml (V_exact against the motor factor, 4 variables), one
// thread, for a few population sizes, median of 3 runs each; the figures side by side:
//   evaluation   the sweep's evaluation of every design (evaluate_design_list)
//   pagmo        NSGA-II's sorting, selection and variation (pagmo2), evaluation excluded
//   bookkeeping  the front so far, the hypervolume per generation, the final ranks
//   checkpoint   serialising the state and writing the checkpoint and its log every generation
//   own / eval   (pagmo + bookkeeping + checkpoint) / evaluation: the target is under 20 %
//   build/bin/pareto_bench [GENERATIONS]
// solver.samples = 100 (the paper's) and 400 (a design four times dearer, as a set of four scenarios
// would be): pagmo's work per generation does not depend on what a design costs.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/pareto.hpp"
#include "io/job.hpp"

namespace {

std::string job_text(int population, int generations, int samples) {
  return "[solver]\nsamples = " + std::to_string(samples) + "\n" + R"([define]
motor = 1.0
"drives.hip.current_torque" = "43 * define.motor"
"drives.hip.braking_torque" = "68 * define.motor"
"drives.hip.stall_torque" = "276 * define.motor"
"drives.knee.current_torque" = "22 * define.motor"
"drives.knee.braking_torque" = "35 * define.motor"
"drives.knee.stall_torque" = "138 * define.motor"
[pareto]
objectives = [ { expr = "V_exact", sense = "maximize" }, { expr = "define.motor", sense = "minimize" } ]
variables = [
  { key = "define.motor", lower = 0.2, upper = 2.0 },
  { key = "robot.l2", lower = 0.13, upper = 0.25 },
  { key = "gait.s", lower = 0.02, upper = 0.60 },
  { key = "gait.x2", lower = -0.30, upper = 0.30 },
]
constraints = [ { expr = "V_exact", min = 0.01 } ]
method = "nsga2"
seed = 1996
population = )" + std::to_string(population) + "\ngenerations = " + std::to_string(generations) + "\n";
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  const int generations = argc > 1 ? std::atoi(argv[1]) : 100;
  const fs::path dir = fs::temp_directory_path() / ("pw_pareto_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::printf("pareto, nsga2, %d generations, 1 thread, median of 3 (seconds)\n", generations);
  std::printf("%8s %10s %12s %10s %10s %12s %11s %10s %11s\n", "samples", "population", "evaluations", "total", "evaluation",
              "pagmo", "bookkeeping", "checkpoint", "own / eval");
  for (int samples : {100, 400})
  for (int population : {32, 64, 128}) {
    struct Row {
      double total, eval, algo, book, ckpt;
      long evaluations;
    };
    std::vector<Row> rows;
    for (int rep = 0; rep < 3; ++rep) {
      const pw::Job job = pw::parse_job(job_text(population, generations, samples), (dir / "bench.toml").string());
      pw::app::ParetoRequest req;
      req.output = (dir / "front.h5").string();
      req.threads = 1;
      req.force = true;
      req.quiet = true;
      const pw::app::ParetoRunResult r = pw::app::pareto_job(job, req);
      rows.push_back({r.seconds, r.evaluation_seconds, r.algorithm_seconds, r.bookkeeping_seconds, r.checkpoint_seconds,
                      r.evaluations});
    }
    std::sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
      return (a.total - a.eval) / a.eval < (b.total - b.eval) / b.eval;
    });
    const Row& m = rows[1];
    std::printf("%8d %10d %12ld %10.4f %10.4f %12.4f %11.4f %10.4f %10.1f%%\n", samples, population, m.evaluations, m.total, m.eval, m.algo,
                m.book, m.ckpt, 100.0 * (m.algo + m.book + m.ckpt) / m.eval);
  }
  std::error_code ec;
  fs::remove_all(dir, ec);
  return 0;
}
