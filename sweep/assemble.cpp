// pipewalker/sweep/assemble.cpp — stage 5 of a run (and of merge): the output assembled from verified chunk and shard files.
#include "sweep/run_stages.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>

#include <tbb/info.h>

#include "core/build_info.hpp"
#include "io/sensitivity_file.hpp"
#include "io/step_file.hpp"
#include "sweep/study_analysis.hpp"
#include "sweep/test_hook.hpp"

namespace pw::sweep_run {
namespace fs = std::filesystem;

namespace {

// `meta` as a file assembled from `src` records it: with the builds that computed the chunks when
// they are not (only) this one (shards or chunks of other builds); `scratch` holds such a copy.
const SweepMeta& with_builds(const SweepMeta& meta, const ChunkSource& src, SweepMeta& scratch) {
  const std::string builds = src.instruction_sets();
  if (builds.empty() || builds == build_instruction_set()) return meta;
  scratch = meta;
  scratch.instruction_set = builds;
  return scratch;
}

// Keeps the best `k` steps offered (V descending, then index), as "best" stores them.
void keep_best(StackedSteps& best, const StackedSteps& offered, std::size_t k) {
  StackedSteps all = best;
  for (std::size_t i = 0; i < offered.count(); ++i) all.append(offered, i);
  std::vector<std::size_t> order(all.count());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return better(all.speed[a], all.design[a], all.speed[b], all.design[b]);
  });
  if (order.size() > k) order.resize(k);
  all.select(order);
  best = std::move(all);
}

}  // namespace

// Writes the final sweep file from every chunk in `src`: copies, never recomputes.
// A sampled study's designs ([sensitivity], [uncertainty]) also get the study's group
// (sweep/study_analysis.hpp), analysed from the results as they are copied; when the analysis
// fails (an output without variance) nothing is written (AnalysisFailed) and the chunks stay.
void assemble_final(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta,
                           ChunkSource& src, SweepTiming timing, double t_start_write, const std::atomic<bool>* stop,
                           bool replace) {
  const ChunkPlan plan = plan_of(meta);
  const auto traj = job.output.trajectories;
  const std::unique_ptr<StudyAnalysis> study = make_study_analysis(job, set);
  SweepMeta scratch;
  const SweepMeta& written = with_builds(meta, src, scratch);
  write_file_atomically(out, replace, [&](hid_t f) {  // without --force: never over a file that appeared
    SweepFileWriter w(f, job, written);
    w.set_encode_runner(tbb_encode_runner(tbb::info::default_concurrency()));
    if (traj == TrajectoryOutput::All) {
      std::uint64_t count = 0;
      for (std::uint64_t c = 0; c < plan.n_chunks; ++c) count += src.steps_in(c);
      w.begin_steps(count);
    }
    StackedSteps best;
    best.n_samples = meta.n_samples;
    ChunkResult r;
    for (std::uint64_t c = 0; c < plan.n_chunks; ++c) {
      if (stop && stop->load()) throw Stopped{};
      src.read(c, r);
      test_hook(TestHookPoint::InAssembly, c + 1, stop);  // tests only (sweep/test_hook.hpp)
      w.write(plan.begin(c), r.columns);
      if (study) study->add(plan.begin(c), r.columns);
      if (traj == TrajectoryOutput::All && r.encoded) w.write_encoded_steps(*r.encoded);  // copied, not recompressed
      else if (traj == TrajectoryOutput::All) w.write_steps(r.steps);
      if (traj == TrajectoryOutput::Best) keep_best(best, r.steps, std::size_t(std::max(job.output.best, 0)));
    }
    if (traj == TrajectoryOutput::Best) {
      w.begin_steps(best.count());
      w.write_steps(best);
    }
    if (study) {
      // the part file goes: no output without its analysis
      if (const std::string why = study->write(f); !why.empty()) throw AnalysisFailed(why + "; '" + out + "' not written");
      test_hook(TestHookPoint::AfterAnalysis, 1, stop);  // tests only (sweep/test_hook.hpp)
    }
    timing.write_seconds += now_seconds() - t_start_write;
    timing.run_seconds += now_seconds() - t_start_write;
    w.finish(timing);
  });
}

// Writes a shard file holding `chunks` from `src`.
void assemble_shard(const std::string& out, const Job& job, const SweepMeta& meta, const SweepPart& part,
                    const std::vector<std::uint64_t>& chunks, ChunkSource& src, SweepTiming timing,
                    double t_start_write, const std::atomic<bool>* stop, bool replace) {
  const ChunkPlan plan = plan_of(meta);
  // "all": the chunk files' step chunks are the shard's (one design a chunk, Fletcher32): they
  // are copied as stored, their checksums verified on every core; the writer only moves bytes.
  if (job.output.trajectories == TrajectoryOutput::All) {
    src.stored_steps = true;
    src.verify_runner = tbb_encode_runner(tbb::info::default_concurrency());
  }
  std::uint64_t n_rows = 0, n_steps = 0;
  for (std::uint64_t c : chunks) {
    n_rows += plan.end(c) - plan.begin(c);
    n_steps += src.steps_in(c);
  }
  SweepMeta scratch;
  const SweepMeta& written = with_builds(meta, src, scratch);
  write_file_atomically(out, replace, [&](hid_t f) {
    PartialWriter w(f, job, written, part, false, chunks, n_rows, n_steps);
    ChunkResult r;
    std::uint64_t taken = 0;
    for (std::uint64_t c : chunks) {
      if (stop && stop->load()) throw Stopped{};
      src.read(c, r);
      test_hook(TestHookPoint::InAssembly, ++taken, stop);  // tests only (sweep/test_hook.hpp)
      w.write_chunk(r);
    }
    timing.write_seconds += now_seconds() - t_start_write;
    timing.run_seconds += now_seconds() - t_start_write;
    w.finish(timing);
  });
}

}  // namespace pw::sweep_run
