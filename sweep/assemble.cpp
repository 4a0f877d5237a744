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
const SweepMeta& with_builds(const SweepMeta& meta, const ChunkSource& src, SweepMeta& scratch,
                            const std::vector<std::uint64_t>& computed = {}) {
  const std::string builds = src.instruction_sets(computed);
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

struct FinalAssembly::Impl {
  std::string out;
  const Job& job;
  ChunkPlan plan;
  ChunkSource& src;
  const std::atomic<bool>* stop;
  SweepMeta scratch;
  std::unique_ptr<StudyAnalysis> study;
  StackedSteps best;              // "best": the best steps of the chunks added so far
  std::uint64_t next = 0;         // the next chunk to add (chunks go in in order)
  std::uint64_t added = 0;        // chunks added, for the test hook
  PartFile file;                  // before the writer: destroyed after it
  std::unique_ptr<SweepFileWriter> w;

  Impl(const std::string& out_, const Job& job_, const DesignSet& set, const SweepMeta& meta, ChunkSource& src_,
       bool replace, const std::atomic<bool>* stop_, const std::vector<std::uint64_t>& computed)
      : out(out_), job(job_), plan(plan_of(meta)), src(src_), stop(stop_), study(make_study_analysis(job_, set)),
        file(out_, replace) {  // without --force: never over a file that appeared
    best.n_samples = meta.n_samples;
    const SweepMeta& written = with_builds(meta, src, scratch, computed);
    guarded([&](hid_t f) {
      w = std::make_unique<SweepFileWriter>(f, job, written);
      w->set_encode_runner(tbb_encode_runner(tbb::info::default_concurrency()));
      // "all": /trajectories grows as the chunks come (their step counts known only then)
      if (job.output.trajectories == TrajectoryOutput::All) w->begin_steps(std::nullopt);
    });
  }

  // `fill` on the file; if it throws, the writer's objects are closed before the partial file
  // is removed (PartFile::write).
  template <class F>
  void guarded(F&& fill) {
    file.write([&](hid_t f) {
      try {
        fill(f);
      } catch (...) {
        w.reset();
        throw;
      }
    });
  }

  // One chunk's results into the file (and the study, and "best").
  void put(const ChunkResult& r) {
    const auto traj = job.output.trajectories;
    w->write(plan.begin(r.chunk), r.columns);
    if (study) study->add(plan.begin(r.chunk), r.columns);
    if (traj == TrajectoryOutput::All && r.encoded) w->write_encoded_steps(*r.encoded);  // copied, not recompressed
    else if (traj == TrajectoryOutput::All) w->write_steps(r.steps);
    if (traj == TrajectoryOutput::Best) keep_best(best, r.steps, std::size_t(std::max(job.output.best, 0)));
    ++next;
    test_hook(TestHookPoint::InAssembly, ++added, stop);  // tests only (sweep/test_hook.hpp)
  }
  // The chunks below `end` not added yet, from their verified files.
  void put_from_files(std::uint64_t end, bool stoppable) {
    ChunkResult r;
    while (next < end) {
      if (stoppable && stop && stop->load()) throw Stopped{};
      src.read(next, r);
      if (r.chunk != next) throw std::logic_error("chunk read out of order");
      put(r);
    }
  }
};

FinalAssembly::FinalAssembly(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta,
                             ChunkSource& src, bool replace, const std::atomic<bool>* stop,
                             const std::vector<std::uint64_t>& computed)
    : impl_(std::make_unique<Impl>(out, job, set, meta, src, replace, stop, computed)) {}

FinalAssembly::~FinalAssembly() = default;

void FinalAssembly::add_computed(const ChunkResult& r) {
  auto& I = *impl_;
  if (r.chunk < I.next) throw std::logic_error("chunk added twice or out of order");
  I.guarded([&](hid_t) {
    I.put_from_files(r.chunk, false);  // the computing loop answers the stop flag
    I.put(r);
  });
  I.file.start_writeback();  // on the writer's thread: the commit then waits for little
}

void FinalAssembly::finish(SweepTiming timing, double t_start_write) {
  auto& I = *impl_;
  if (I.stop && I.stop->load()) throw Stopped{};
  I.guarded([&](hid_t f) {
    I.put_from_files(I.plan.n_chunks, true);
    if (I.job.output.trajectories == TrajectoryOutput::Best) {
      I.w->begin_steps(I.best.count());
      I.w->write_steps(I.best);
    }
    if (I.study) {
      // the part file goes: no output without its analysis
      if (const std::string why = I.study->write(f); !why.empty())
        throw AnalysisFailed(why + "; '" + I.out + "' not written");
      test_hook(TestHookPoint::AfterAnalysis, 1, I.stop);  // tests only (sweep/test_hook.hpp)
    }
    timing.write_seconds += now_seconds() - t_start_write;
    timing.run_seconds += now_seconds() - t_start_write;
    I.w->finish(timing);
    I.w.reset();
  });
  I.file.commit();
}

void assemble_final(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta,
                    ChunkSource& src, SweepTiming timing, double t_start_write, const std::atomic<bool>* stop,
                    bool replace) {
  FinalAssembly a(out, job, set, meta, src, replace, stop);
  a.finish(timing, t_start_write);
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
