// Sweep throughput: designs per second (exact mode, trajectories "none") at 1 and 2 threads,
// and the HDF5 writing's share of the run (chunk files + assembly).
//   build/bin/sweep_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "io/job.hpp"
#include "sweep/run.hpp"

namespace {

// 61 x 39 x 61 = 145,119 designs of the default 100 samples per step.
const char* kJob = R"(
[sweep]
axes = [
  { key = "robot.l2", from = 0.13, to = 0.25, step = 0.002 },
  { key = "gait.s", from = 0.02, to = 0.40, step = 0.01 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.005 },
]
)";

void BM_Sweep(benchmark::State& state) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pw_sweep_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const pw::Job job = pw::parse_job(kJob, "bench.toml");
  pw::SweepOptions opt;
  opt.output = (dir / "bench.h5").string();
  opt.threads = int(state.range(0));
  opt.force = true;
  opt.quiet = true;
  double designs = 0, compute = 0, write = 0, run = 0;
  for (auto _ : state) {
    const pw::SweepSummary s = pw::run_sweep(job, opt);
    designs += double(s.computed);
    compute += s.compute_seconds;
    write += s.write_seconds;
    run += s.run_seconds;
  }
  state.counters["designs"] = designs / double(state.iterations());
  state.counters["designs_per_second"] = compute > 0 ? designs / compute : 0;
  state.counters["write_share_pct"] = run > 0 ? 100 * write / run : 0;
  state.counters["write_s"] = write / double(state.iterations());
  fs::remove_all(dir);
}
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->Iterations(2)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
