// [scenarios] cost: a design in k scenarios should cost k evaluations and nothing beyond. For
// k = 1, 3, 10, 30 pipe inclinations, side by side in one run (alternately, median of --reps):
//   A  one sweep with [scenarios] (k scenarios per design), and
//   B  k sweeps without, each with one scenario's inclination in the job,
// over the same grid of designs, as the evaluator alone (Evaluator::run, no files) and as whole
// runs (run_sweep: chunk files, the final file). Prints its own table: the time per evaluation
// (design x scenario) of A and B, wall and CPU (the work, on a shared machine), and their ratio
// A / B (1.00: no overhead).
//   build/bin/scenarios_bench [--threads N] [--reps R] [--designs-scale S]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "io/job.hpp"
#include "sweep/design_set.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/run.hpp"

namespace {

namespace fs = std::filesystem;

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
// CPU seconds of the process (every thread): the work done, whatever else runs on the machine.
double cpu() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double least(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

std::string num(double v) {
  char buf[40];
  for (int p = 1; p <= 17; ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// The grid: l2 x s x x2 around the paper's designs (most of them walk: a full evaluation each),
// 3 x (24 scale + 1) x 8 designs.
std::string grid(int scale) {
  return "[sweep]\naxes = [ { key = \"robot.l2\", values = [0.15, 0.19, 0.23] },\n"
         "  { key = \"gait.s\", from = 0.1, to = 0.34, step = " + num(0.01 / scale) + " },\n"
         "  { key = \"gait.x2\", from = 0.04, to = 0.18, step = 0.02 } ]\n";
}

std::vector<double> inclinations(int k) {
  std::vector<double> v;
  for (int j = 0; j < k; ++j) v.push_back(k == 1 ? 0.0 : -M_PI / 2 + M_PI * j / (k - 1));
  return v;
}

std::string scenarios_table(const std::vector<double>& inc) {
  std::string s = "[scenarios]\naxes = [ { key = \"pipe.inclination\", values = [";
  for (std::size_t j = 0; j < inc.size(); ++j) s += (j ? ", " : "") + num(inc[j]);
  return s + "] } ]\n";
}

// Evaluator::run over every design of the job's set; (wall, CPU) seconds.
std::pair<double, double> evaluate(const pw::Job& job, int threads) {
  const auto set = pw::make_design_set(job);
  pw::Evaluator ev(threads, pw::scenario_set(job));
  pw::SweepColumns c;
  const double t0 = now(), c0 = cpu();
  ev.run(0, std::size_t(set->count()), [&](std::uint64_t i) { return set->design_at(i); }, c);
  return {now() - t0, cpu() - c0};
}

// run_sweep to a file; (compute, whole run, CPU of the whole run) seconds.
struct SweepTimes {
  double compute = 0, run = 0, cpu = 0;
};
SweepTimes sweep(const pw::Job& job, int threads, const std::string& out) {
  pw::SweepOptions opt;
  opt.output = out;
  opt.threads = threads;
  opt.force = true;
  opt.quiet = true;
  const double c0 = cpu();
  const pw::SweepSummary s = pw::run_sweep(job, opt);
  return {s.compute_seconds, s.run_seconds, cpu() - c0};
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, reps = 3, scale = 4;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--reps")) reps = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--designs-scale")) scale = std::atoi(argv[i + 1]);
  }
  const fs::path dir = fs::temp_directory_path() / ("pw_scenarios_bench_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string g = grid(scale);
  const std::uint64_t n = pw::make_design_set(pw::parse_job(g, "grid.toml"))->count();
  std::printf("%llu designs, %d threads, median of %d (A and B alternately); us per evaluation (design x scenario)\n",
              static_cast<unsigned long long>(n), threads, reps);
  std::printf("%4s %11s | %8s %8s %6s | %8s %8s %6s %6s | %8s %8s %6s | %8s %8s %6s\n", "k", "evaluations", "eval A",
              "eval B", "A/B", "cpu A", "cpu B", "A/B", "(min)", "run A", "run B", "A/B", "runcpu A", "runcpu B", "A/B");
  for (int k : {1, 3, 10, 30}) {
    const auto inc = inclinations(k);
    const pw::Job with = pw::parse_job(g + scenarios_table(inc), "with.toml");
    std::vector<pw::Job> each;
    for (double d : inc) each.push_back(pw::parse_job("pipe.inclination = " + num(d) + "\n" + g, "each.toml"));
    std::vector<double> ea, eb, pa, pb, ra, rb, qa, qb;
    for (int r = 0; r < reps; ++r) {
      const auto [w1, c1] = evaluate(with, threads);
      ea.push_back(w1);
      pa.push_back(c1);
      double w = 0, c = 0;
      for (const auto& j : each) {
        const auto [w2, c2] = evaluate(j, threads);
        w += w2;
        c += c2;
      }
      eb.push_back(w);
      pb.push_back(c);
      const SweepTimes a = sweep(with, threads, (dir / "a.h5").string());
      ra.push_back(a.run);
      qa.push_back(a.cpu);
      double rs = 0, qs = 0;
      for (const auto& j : each) {
        const SweepTimes b = sweep(j, threads, (dir / "b.h5").string());
        rs += b.run;
        qs += b.cpu;
      }
      rb.push_back(rs);
      qb.push_back(qs);
    }
    const double evals = double(n) * k, us = 1e6 / evals;
    auto cols = [&](const std::vector<double>& a, const std::vector<double>& b) {
      std::printf(" | %8.2f %8.2f %6.3f", median(a) * us, median(b) * us, median(a) / median(b));
    };
    std::printf("%4d %11.0f", k, evals);
    cols(ea, eb);
    cols(pa, pb);
    std::printf(" %6.3f", least(pa) / least(pb));
    cols(ra, rb);
    cols(qa, qb);
    std::printf("\n");
  }
  std::printf("eval / cpu: Evaluator::run alone, wall / CPU time of every thread (medians; (min): the ratio of the "
              "least CPU times); run / runcpu: run_sweep's whole run (chunk files, the final file), wall / CPU\n");
  fs::remove_all(dir);
  return 0;
}
