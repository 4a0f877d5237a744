// pipewalker/sweep/run.cpp — a sweep run, stage by stage (sweep/run_stages.hpp), and its options.
#include "sweep/run.hpp"
#include "sweep/threads.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <future>
#include <memory>

#include <tbb/info.h>

#include "io/large_buffer.hpp"
#include "io/output_safety.hpp"
#include "sweep/run_stages.hpp"
#include "sweep/test_hook.hpp"

namespace pw {
namespace fs = std::filesystem;
using namespace sweep_run;

// ---- options -----------------------------------------------------------------------------------

void SweepOptions::validate() const {
  check_threads(threads, "-j");  // sweep/threads.hpp
  if (shard_count != 0 || shard_index != 0)
    if (shard_count < 1 || shard_index < 1 || shard_index > shard_count)
      throw InputError("--shard K/N: expected 1 <= K <= N, got " + std::to_string(shard_index) + "/" +
                       std::to_string(shard_count));
}

std::pair<int, int> parse_shard(const std::string& text) {
  auto slash = text.find('/');
  auto digits = [](const std::string& s) {
    return !s.empty() && s.size() < 7 && std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  };
  if (slash == std::string::npos || !digits(text.substr(0, slash)) || !digits(text.substr(slash + 1)))
    throw InputError("--shard: expected K/N (1-based shard K of N), got '" + text + "'");
  int k = std::stoi(text.substr(0, slash)), n = std::stoi(text.substr(slash + 1));
  if (n < 1 || k < 1 || k > n) throw InputError("--shard " + text + ": expected 1 <= K <= N");
  return {k, n};
}

std::string default_sweep_output(const Job& job, int k, int n) {
  fs::path base;
  if (!job.output.file.empty()) {
    base = job.output.file;
  } else {
    std::string stem = fs::path(job.path).stem().string();
    base = fs::path("results") / ((stem.empty() ? std::string("sweep") : stem) + ".h5");
  }
  // A job describing several studies: each study's file its own (FILE.sensitivity.h5, ...).
  const int studies = int(job.sweep.present()) + int(job.sensitivity.present) + int(job.uncertainty.present);
  if (studies > 1 && job.study != Study::Sweep)
    base = base.parent_path() / (base.stem().string() + "." + std::string(word(job.study)) +
                                 (base.extension().empty() ? std::string(".h5") : base.extension().string()));
  if (n > 0) {
    std::string ext = base.extension().string();
    base = base.parent_path() /
           (base.stem().string() + ".shard-" + std::to_string(k) + "-of-" + std::to_string(n) + (ext.empty() ? ".h5" : ext));
  }
  return base.string();
}

std::string chunk_directory(const std::string& output) { return output + ".chunks"; }

std::unique_ptr<DesignSet> check_sweep_design_set(const Job& job, const std::atomic<bool>* stop) {
  std::unique_ptr<DesignSet> set = make_design_set(job, stop);
  if (job.output.trajectories != TrajectoryOutput::None && set->varies("solver.samples"))
    throw InputError(job.path + ": [output] trajectories = \"" + trajectories_name(job.output.trajectories) +
                     "\" needs one sample count: do not vary solver.samples");
  if (job.output.trajectories == TrajectoryOutput::Best && job.output.best < 1)
    throw InputError(job.path + ": [output] best: expected an integer >= 1");
  if (set->count() == 0) throw InputError(job.path + ": [sweep]: no designs");
  return set;
}

SweepGrid check_sweep_job(const Job& job, const std::atomic<bool>* stop) {
  if (!job.sweep.present())
    throw InputError(job.path + ": no [sweep] axes: nothing to sweep (expected [sweep] axes = [{ key = ..., values = [...] }, ...])");
  SweepGrid grid(job.sweep, stop);
  if (job.output.trajectories != TrajectoryOutput::None && grid.sweeps("solver.samples"))
    throw InputError(job.path + ": [output] trajectories = \"" + trajectories_name(job.output.trajectories) +
                     "\" needs one sample count: do not sweep solver.samples");
  if (job.output.trajectories == TrajectoryOutput::Best && job.output.best < 1)
    throw InputError(job.path + ": [output] best: expected an integer >= 1");
  return grid;
}

std::string summary_line(const SweepSummary& s) {
  char buf[256];
  const double share = s.run_seconds > 0 ? 100.0 * s.write_seconds / s.run_seconds : 0.0;
  std::snprintf(buf, sizeof buf, "%llu designs in %.3g s (%.0f designs/s, %d thread%s); writing %.3g s (%.1f%% of run)",
                static_cast<unsigned long long>(s.computed), s.compute_seconds, s.designs_per_second, s.threads,
                s.threads == 1 ? "" : "s", s.write_seconds, share);
  std::string line = buf;
  if (s.scenarios > 1) {  // "27 designs" are 27 x k evaluations
    const auto at = line.find(" designs in ");
    line.insert(at + 8, " x " + std::to_string(s.scenarios) + " scenarios");
  }
  if (s.encode_seconds > 0) {
    std::snprintf(buf, sizeof buf, "; trajectories compressed by the workers in %.3g s (%.3g s of CPU)", s.encode_seconds,
                  s.encode_cpu_seconds);
    line += buf;
  }
  if (s.chunk_write_seconds > 0 && s.output_rows_seconds > 0) {
    std::snprintf(buf, sizeof buf, "; chunk files %.3g s and the output's rows %.3g s, in the background",
                  s.chunk_write_seconds, s.output_rows_seconds);
    line += buf;
  } else if (s.chunk_write_seconds > 0) {
    std::snprintf(buf, sizeof buf, "; chunk files %.3g s, in the background", s.chunk_write_seconds);
    line += buf;
  }
  if (s.prepare_seconds >= 0.0005) {
    std::snprintf(buf, sizeof buf, "; preparing %.3g s", s.prepare_seconds);
    line += buf;
  }
  if (s.skipped > 0) line += "; " + std::to_string(s.skipped) + " designs reused from an earlier run";
  return line;
}

SweepSummary run_sweep(const Job& job, const SweepOptions& opt) {
  const double t_run = now_seconds();
  opt.validate();
  // every trajectory: the workers' MBs of compressed bytes from the one advised heap
  if (job.output.trajectories == TrajectoryOutput::All) share_one_heap();
  check_test_hook();
  SweepSummary sum;
  std::unique_ptr<DesignSet> prepared;
  try {  // a 10^7-point axis takes a while to check: the stop flag is honoured meanwhile
    prepared = check_sweep_design_set(job, opt.stop);
  } catch (const PreparationStopped&) {
    sum.interrupted = true;
    sum.output = opt.output;
    sum.prepare_seconds = sum.run_seconds = now_seconds() - t_run;
    return sum;
  }
  const DesignSet& set = *prepared;
  const RunPlan r = plan_run(job, set, opt);
  sum.output = r.out;
  sum.scenarios = std::max<std::uint64_t>(1, r.meta.n_scenarios);

  if (output_already_done(r, opt, sum)) {
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }
  const std::unique_ptr<DirLock> lock = open_work_dir(r, job, opt);

  ChunkSource src;
  src.plan = r.plan;
  src.meta = &r.meta;
  double resumed_compute = 0.0;
  const std::vector<std::uint64_t> todo = reuse_finished_chunks(r, src, sum, resumed_compute);
  sum.chunks_total = r.chunks.size();
  for (std::uint64_t c : r.chunks) sum.n_designs += r.plan.end(c) - r.plan.begin(c);

  const int threads = opt.threads > 0 ? opt.threads : tbb::info::default_concurrency();
  sum.threads = threads;
  sum.prepare_seconds = now_seconds() - t_run;
  // A whole run's output is opened now (while the first chunk is computed) and filled as the
  // chunks come; a stopped run removes it.
  OpeningAssembly opening;
  if (r.part.whole())
    opening.creating = std::async(std::launch::async, [&] {
      return std::make_unique<FinalAssembly>(r.out, job, set, r.meta, src, opt.force, opt.stop, todo, &r);
    });
  const bool complete = compute_chunks(job, set, r, todo, opt, threads, src, sum, r.part.whole() ? &opening : nullptr);
  FinalAssembly* assembly = opening.get();  // what its creation threw, if nothing asked before
  sum.chunks_done = src.where.size();
  sum.designs_per_second = sum.compute_seconds > 0 ? double(sum.computed) / sum.compute_seconds : 0.0;
  if (!complete) {
    sum.interrupted = true;
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }

  // Stage 5: the output finished (the chunks of earlier runs put in from their verified files) or
  // a shard assembled from the verified chunk files; then the chunk directory goes.
  const double t_write = now_seconds();
  const double total_compute = resumed_compute + sum.compute_seconds;
  SweepTiming timing;
  timing.threads = threads;
  timing.compute_seconds = total_compute;
  timing.write_seconds = sum.write_seconds;
  timing.run_seconds = t_write - t_run;  // the writer adds its share
  timing.designs_per_second = total_compute > 0 ? double(sum.n_designs) / total_compute : 0.0;
  try {
    if (assembly)
      assembly->finish(timing, t_write);
    else
      assemble_shard(r.out, job, r.meta, r.part, r.chunks, src, timing, t_write, opt.stop, opt.force);
  } catch (const AnalysisFailed& e) {  // the chunks stay: the computed designs are not lost
    throw InputError(std::string(e.what()) + "; the computed designs stay in '" + r.dir +
                     "' (--resume reads them again without computing)");
  } catch (const Stopped&) {  // chunks kept: --resume assembles again
    sum.interrupted = true;
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }
  opening.assembly.reset();
  sum.assemble_seconds = now_seconds() - t_write;
  sum.write_seconds += sum.assemble_seconds;
  src.files.clear();
  try {
    remove_owned_directory(r.dir);
  } catch (const std::exception& e) {  // the output is complete: a leftover directory is only untidy
    std::fprintf(stderr, "pipewalker: warning: could not remove '%s': %s\n", r.dir.c_str(), e.what());
    // (the user's own files in it are never removed: io/output_safety.hpp)
  }
  sum.run_seconds = now_seconds() - t_run;
  return sum;
}

}  // namespace pw
