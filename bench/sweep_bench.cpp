// Sweep throughput and its split at 1 and 2 threads (issue 22, item 17): a 400,000-design grid of
// cheap designs (solver.samples = 20, trajectories "none"), the run's seconds in evaluation,
// chunk-file writing and the output's rows (a background thread, overlapping evaluation), waiting for it,
// final assembly and in all; then the ratio of 1 thread's to 2 threads' seconds, per part; then
// five pairs (-j 1, -j 2) back to back and their median ratio.
//   build/bin/sweep_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/job.hpp"
#include "sweep/run.hpp"

namespace {

// 4000 x 100 = 400,000 designs of 20 samples per step.
const char* kJob = R"(
[gait]
tau_ratio = 0.05
[solver]
samples = 20
[sweep]
axes = [
  { key = "gait.s", from = 0.05, to = 0.4499, step = 0.0001 },
  { key = "gait.tau_ratio", from = 0.05, to = 0.0995, step = 0.0005 },
]
)";

struct Split {
  double eval = 0, chunk_files = 0, output_rows = 0, wait = 0, assembly = 0, total = 0;
  int runs = 0;
};
std::map<int, Split>& splits() {
  static std::map<int, Split> s;
  return s;
}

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
  double designs = 0;
  Split& sp = splits()[opt.threads];
  for (auto _ : state) {
    const pw::SweepSummary s = pw::run_sweep(job, opt);
    designs += double(s.computed);
    sp.eval += s.compute_seconds;
    sp.chunk_files += s.chunk_write_seconds;
    sp.output_rows += s.output_rows_seconds;
    sp.wait += s.write_seconds - s.assemble_seconds;
    sp.assembly += s.assemble_seconds;
    sp.total += s.run_seconds;
    ++sp.runs;
  }
  const double it = double(state.iterations());
  state.counters["designs"] = designs / it;
  state.counters["eval_s"] = sp.eval / sp.runs;
  state.counters["chunk_files_s"] = sp.chunk_files / sp.runs;
  state.counters["output_rows_s"] = sp.output_rows / sp.runs;
  state.counters["wait_s"] = sp.wait / sp.runs;
  state.counters["assembly_s"] = sp.assembly / sp.runs;
  state.counters["total_s"] = sp.total / sp.runs;
  state.counters["designs_per_second"] = sp.total > 0 ? designs / sp.total : 0;
  fs::remove_all(dir);
}
BENCHMARK(BM_Sweep)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();

// The ratio again from pairs run back to back (-j 1, then -j 2, `pairs` times): each pair sees
// the same load on a shared machine; the median pair is the figure to quote.
void alternate(int pairs) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pw_sweep_pairs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const pw::Job job = pw::parse_job(kJob, "bench.toml");
  std::vector<double> whole, eval;
  std::printf("\n%-6s %12s %12s %10s %10s\n", "pair", "-j 1 total_s", "-j 2 total_s", "whole", "evaluation");
  for (int k = 0; k < pairs; ++k) {
    pw::SweepSummary s[2];
    for (int t = 1; t <= 2; ++t) {
      pw::SweepOptions opt;
      opt.output = (dir / "pair.h5").string();
      opt.threads = t;
      opt.force = true;
      opt.quiet = true;
      s[t - 1] = pw::run_sweep(job, opt);
    }
    whole.push_back(s[0].run_seconds / s[1].run_seconds);
    eval.push_back(s[0].compute_seconds / s[1].compute_seconds);
    std::printf("%-6d %12.3f %12.3f %9.2fx %9.2fx\n", k + 1, s[0].run_seconds, s[1].run_seconds, whole.back(), eval.back());
  }
  std::sort(whole.begin(), whole.end());
  std::sort(eval.begin(), eval.end());
  std::printf("median of %d pairs: whole run %.2fx, evaluation %.2fx (target >= 1.85x for the whole run)\n", pairs,
              whole[whole.size() / 2], eval[eval.size() / 2]);
  fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  std::printf("\n%-10s %10s %14s %14s %10s %10s %10s\n", "threads", "eval_s", "chunk_files_s", "output_rows_s", "wait_s",
              "assembly_s", "total_s");
  for (const auto& [t, s] : splits())
    std::printf("%-10d %10.3f %14.3f %14.3f %10.3f %10.3f %10.3f\n", t, s.eval / s.runs, s.chunk_files / s.runs,
                s.output_rows / s.runs, s.wait / s.runs, s.assembly / s.runs, s.total / s.runs);
  if (splits().count(1) && splits().count(2)) {
    const Split &a = splits()[1], &b = splits()[2];
    std::printf("ratio 1/2: evaluation %.2fx, whole run %.2fx (target >= 1.85x)\n", (a.eval / a.runs) / (b.eval / b.runs),
                (a.total / a.runs) / (b.total / b.runs));
  }
  alternate(5);
  return 0;
}
