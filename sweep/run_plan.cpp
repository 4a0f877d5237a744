// pipewalker/sweep/run_plan.cpp — what a run computes and writes, resolved before any work: the file meta, the chunks, the paths.
#include "sweep/run_stages.hpp"
#include "sweep/scenarios.hpp"

#include <cstdio>
#include <filesystem>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "io/fingerprint.hpp"

namespace pw::sweep_run {
namespace fs = std::filesystem;

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* trajectories_name(TrajectoryOutput t) {
  return word(t).data();
}

std::string shard_text(int k, int n) { return n > 0 ? std::to_string(k) + "/" + std::to_string(n) : "1/1"; }

SweepMeta make_meta(const Job& job, const DesignSet& set) {
  SweepMeta m;
  const JobFingerprint fp = resolved_fingerprint(job);  // once per run (O(n) text for a point list)
  m.fingerprint = fp.hash;
  m.resolved = fp.text;
  const ScenarioSet scenarios = scenario_set(job);
  const ChunkPlan plan = plan_chunks(set.count(), job.output.trajectories, job.design.solver.samples, scenarios.count());
  m.n_designs = plan.n_designs;
  m.chunk_size = plan.chunk_size;
  m.n_chunks = plan.n_chunks;
  m.axes = set.coordinates();
  m.mode = std::string(word(job.design.solver.mode));
  m.trajectories = trajectories_name(job.output.trajectories);
  m.best = job.output.trajectories == TrajectoryOutput::Best ? job.output.best : 0;
  m.n_samples = job.design.solver.samples + 1;
  m.v_max = set.v_max();
  m.precision = job.output.precision;
  m.compression = job.output.compression;
  m.variables = set.variables();
  if (scenarios.present()) {
    m.n_scenarios = scenarios.count();
    m.scenario_variables = scenarios.variables();
  }
  m.attributes = set.attributes();
  return m;
}

// An encode runner on `threads` TBB threads (the final file's trajectory chunks).
EncodeRunner tbb_encode_runner(int threads) {
  auto arena = std::make_shared<tbb::task_arena>(threads);
  auto scratch = std::make_shared<tbb::enumerable_thread_specific<ChunkScratch>>();
  return [arena, scratch](std::size_t tasks, const std::function<void(std::size_t, ChunkScratch&)>& task) {
    arena->execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        ChunkScratch& s = scratch->local();
        for (std::size_t t = r.begin(); t != r.end(); ++t) task(t, s);
      });
    });
  };
}

ChunkPlan plan_of(const SweepMeta& m) {
  ChunkPlan p;
  p.n_designs = m.n_designs;
  p.chunk_size = m.chunk_size;
  p.n_chunks = m.n_chunks;
  return p;
}

// Chunks of shard K of N (all chunks without sharding).
std::vector<std::uint64_t> shard_chunks(const ChunkPlan& plan, int k, int n) {
  std::vector<std::uint64_t> c;
  for (std::uint64_t i = 0; i < plan.n_chunks; ++i)
    if (n <= 0 || int(i % std::uint64_t(n)) + 1 == k) c.push_back(i);
  return c;
}

std::string chunk_path(const std::string& dir, std::uint64_t c) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "chunk-%08llu.h5", static_cast<unsigned long long>(c));
  return (fs::path(dir) / buf).string();
}

RunPlan plan_run(const Job& job, const DesignSet& set, const SweepOptions& opt) {
  RunPlan r;
  r.meta = make_meta(job, set);
  r.plan = plan_of(r.meta);
  if (opt.sharded()) r.part = SweepPart{opt.shard_index, opt.shard_count};
  r.out = opt.output.empty() ? default_sweep_output(job, opt.shard_index, opt.shard_count) : opt.output;
  r.dir = chunk_directory(r.out);
  r.fp = fingerprint_hex(r.meta.fingerprint);
  r.chunks = shard_chunks(r.plan, opt.shard_index, opt.shard_count);
  return r;
}

}  // namespace pw::sweep_run
