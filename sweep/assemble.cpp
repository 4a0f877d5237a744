// pipewalker/sweep/assemble.cpp — stage 5 of a run (and of merge): the output assembled from verified chunk and shard files.
#include "sweep/run_stages.hpp"

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <set>
#include <utility>

#include <tbb/info.h>

#include "core/build_info.hpp"
#include "io/output_safety.hpp"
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

// The path of a whole "all" run's part file in its chunk directory: the next run number there,
// one more than any part file's there and any a chunk file in `src` names (which may be gone: its
// name is never given to another file while a chunk file refers to it). The directory is locked.
std::string run_part_path(const RunPlan& run, const ChunkSource& src) {
  std::uint64_t last = 0;
  for (const auto& e : fs::directory_iterator(run.dir))
    last = std::max(last, run_part_file_number(e.path().filename().string()));
  for (const auto& f : src.files) last = std::max(last, run_part_file_number(f.part_file));
  return (fs::path(run.dir) / run_part_file_name(last + 1)).string();
}

bool run_writes_chunk_files(const RunPlan* run, const Job& job) {
  return run && run->part.whole() && job.output.trajectories == TrajectoryOutput::All;
}

}  // namespace

struct FinalAssembly::Impl {
  std::string out;
  const Job& job;
  ChunkPlan plan;
  ChunkSource& src;
  const std::atomic<bool>* stop;
  const DesignSet& set;
  const SweepMeta& meta;
  SweepMeta scratch;
  std::unique_ptr<StudyAnalysis> study;
  StackedSteps best;              // "best": the best steps of the chunks added so far
  std::uint64_t next = 0;         // the next chunk to add (chunks go in in order)
  std::uint64_t added = 0;        // chunks added, for the test hook
  const RunPlan* run;             // writing the chunk files (writes_chunk_files), else null
  PartFile file;                  // before the writer: destroyed after it
  std::string part_name;          // run: the part file's name in run->dir
  std::map<std::string, std::set<std::uint64_t>> referring;  // run: earlier part files -> chunks whose files refer to them
  std::unique_ptr<SweepFileWriter> w;

  Impl(const std::string& out_, const Job& job_, const DesignSet& set_, const SweepMeta& meta_, ChunkSource& src_,
       bool replace, const std::atomic<bool>* stop_, const std::vector<std::uint64_t>& computed, const RunPlan* run_)
      : out(out_), job(job_), plan(plan_of(meta_)), src(src_), stop(stop_), set(set_), meta(meta_),
        study(make_study_analysis(job_, set_)),
        run(run_writes_chunk_files(run_, job_) ? run_ : nullptr),
        // without --force: never over a file that appeared
        file(out_, replace, run ? run_part_path(*run, src_) : std::string(), run != nullptr) {
    best.n_samples = meta.n_samples;
    if (run) {
      part_name = fs::path(file.part_path()).filename().string();
      for (const auto& [c, where] : src.where)
        if (const std::string& p = src.files[where.file].part_file; !p.empty()) referring[p].insert(c);
    }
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

  // One chunk's results into the file (and the study, and "best"); a run's chunk file of it too.
  ChunkWriteTimes put(ChunkResult& r, bool from_file) {
    ChunkWriteTimes took;
    const double t0 = now_seconds();
    const auto traj = job.output.trajectories;
    w->write(plan.begin(r.chunk), r.columns);
    if (study) study->add(plan.begin(r.chunk), r.columns);
    if (traj == TrajectoryOutput::All && r.encoded) {  // copied, not recompressed
      if (from_file && r.chunk + 1 == plan.n_chunks) r.encoded->edge = edges_after(*r.encoded);
      std::vector<std::vector<std::uint64_t>> addresses = w->write_encoded_steps(*r.encoded);
      if (run) {
        r.encoded->part_file = part_name;
        r.encoded->addresses = std::move(addresses);
      }
    } else if (traj == TrajectoryOutput::All) {
      w->write_steps(r.steps);
    }
    if (traj == TrajectoryOutput::Best) keep_best(best, r.steps, std::size_t(std::max(job.output.best, 0)));
    ++next;
    test_hook(TestHookPoint::InAssembly, ++added, stop);  // tests only (sweep/test_hook.hpp)
    took.output = now_seconds() - t0;
    if (run && r.encoded) {
      record(r, from_file);
      took.chunk_files = now_seconds() - t0 - took.output;
    }
    return took;
  }
  // The edge chunks after the last chunk's encoded steps `e`, read from its file (a chunk file
  // does not keep the open rows): their steps computed again, encoded through the final pipeline.
  std::vector<EncodedChunk> edges_after(const EncodedSteps& e) {
    StackedChunker chunker(final_trajectory_arrays(meta), final_trajectory_codec(meta));
    restore_open_rows(chunker, e.first_row + e.n_rows, plan.n_chunks, src, set, job, meta);
    return chunker.encode_open();
  }
  // Chunk r's file, recording where its trajectory chunks are in this part file, once they are
  // durable there (a chunk from an earlier run's file: its file again, in place, atomically);
  // an earlier part file no chunk file refers to any more goes.
  void record(const ChunkResult& r, bool from_file) {
    file.sync_data();
    if (!from_file) {
      write_chunk_file(chunk_path(run->dir, r.chunk), job, run->meta, run->part, r);
      return;
    }
    ChunkSource::File& f = src.files[src.where.at(r.chunk).file];
    SweepMeta as_computed;  // as the chunk file had it: the build that computed the chunk
    const SweepMeta* m = &run->meta;
    if (f.instruction_set != run->meta.instruction_set) {
      as_computed = run->meta;
      as_computed.instruction_set = f.instruction_set;
      m = &as_computed;
    }
    write_chunk_file(chunk_path(run->dir, r.chunk), job, *m, run->part, r);
    const std::string before = std::exchange(f.part_file, part_name);
    if (before == part_name) throw std::logic_error("a chunk file names the part file being written");
    if (auto it = referring.find(before); it != referring.end() && it->second.erase(r.chunk) && it->second.empty()) {
      referring.erase(it);
      remove_run_part_file(run->dir, before);
    }
  }
  // The chunks below `end` not added yet, from their verified files.
  void put_from_files(std::uint64_t end, bool stoppable) {
    ChunkResult r;
    while (next < end) {
      if (stoppable && stop && stop->load()) throw Stopped{};
      src.read(next, r);
      if (r.chunk != next) throw std::logic_error("chunk read out of order");
      put(r, true);
    }
  }
};

FinalAssembly::FinalAssembly(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta,
                             ChunkSource& src, bool replace, const std::atomic<bool>* stop,
                             const std::vector<std::uint64_t>& computed, const RunPlan* run)
    : impl_(std::make_unique<Impl>(out, job, set, meta, src, replace, stop, computed, run)) {}

FinalAssembly::~FinalAssembly() = default;

bool FinalAssembly::writes_chunk_files() const { return impl_->run != nullptr; }

ChunkWriteTimes FinalAssembly::add_computed(ChunkResult& r) {
  auto& I = *impl_;
  if (r.chunk < I.next) throw std::logic_error("chunk added twice or out of order");
  ChunkWriteTimes took;
  I.guarded([&](hid_t) {
    I.put_from_files(r.chunk, false);  // the computing loop answers the stop flag
    took = I.put(r, false);
  });
  if (!I.run) I.file.start_writeback();  // on the writer's thread: the commit then waits for little
  return took;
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
