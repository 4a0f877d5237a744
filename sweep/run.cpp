#include "sweep/run.hpp"
#include "sweep/threads.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <queue>
#include <sstream>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include "core/build_info.hpp"
#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file.hpp"
#include "io/fingerprint.hpp"
#include "io/output_safety.hpp"
#include "sweep/design_set.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/manifest.hpp"
#include "sweep/progress.hpp"
#include "sweep/trajectory_encoder.hpp"
#include "sweep/sensitivity_table.hpp"

namespace pw {
namespace fs = std::filesystem;

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* trajectories_name(TrajectoryOutput t) {
  return word(t).data();
}

std::string shard_text(int k, int n) { return n > 0 ? std::to_string(k) + "/" + std::to_string(n) : "1/1"; }

SweepMeta make_meta(const Job& job, const DesignSet& set) {
  SweepMeta m;
  m.fingerprint = job_fingerprint(job);
  const ChunkPlan plan = plan_chunks(set.count(), job.output.trajectories, job.design.solver.samples);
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

bool has_chunk_files(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    auto name = e.path().filename().string();
    if (name.rfind("chunk-", 0) == 0 && e.path().extension() == ".h5") return true;
  }
  return false;
}

// An exclusive lock on DIR/LOCK for the life of the run: two runs never share a chunk dir.
class DirLock {
 public:
  explicit DirLock(const std::string& dir) {
    const std::string p = (fs::path(dir) / "LOCK").string();
    fd_ = ::open(p.c_str(), O_CREAT | O_RDWR, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot create " + p);
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      fd_ = -1;
      throw InputError("another pipewalker run is writing '" + dir + "'");
    }
  }
  ~DirLock() {
    if (fd_ >= 0) ::close(fd_);
  }
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};

// ---- evaluation ----------------------------------------------------------------------------

// The better of two stored designs: higher V, then lower index (the order of "best").
bool better(double va, std::uint64_t ia, double vb, std::uint64_t ib) { return va > vb || (va == vb && ia < ib); }

// Positions of the `k` best designs of `c` (feasible, V > 0 finite), best first.
std::vector<std::size_t> best_rows(const SweepColumns& c, std::uint64_t begin, std::size_t k) {
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c.feasible[i] && c.V[i] > 0 && std::isfinite(c.V[i])) rows.push_back(i);
  const std::size_t take = std::min(k, rows.size());
  std::partial_sort(rows.begin(), rows.begin() + std::ptrdiff_t(take), rows.end(), [&](std::size_t a, std::size_t b) {
    return better(c.V[a], begin + a, c.V[b], begin + b);
  });
  rows.resize(take);
  return rows;
}

struct Evaluator {
  const Job& job;
  const DesignSet& set;
  tbb::task_arena& arena;
  tbb::enumerable_thread_specific<SpeedWorkspace>& workspaces;
  const std::atomic<bool>* stop;
  Progress& progress;

  bool stopped() const { return stop && stop->load(std::memory_order_relaxed); }

  // Evaluates [begin, end) into out.columns, and the steps the output keeps ("all": every design
  // with a step; "best": the chunk's best), each with the model it was evaluated with. Returns
  // false when stopped before the end.
  bool run(std::uint64_t begin, std::uint64_t end, ChunkResult& out) {
    const std::size_t n = std::size_t(end - begin);
    SweepColumns& c = out.columns;
    c.resize(n);
    out.begin = begin;
    out.steps.clear();
    out.steps.n_samples = job.design.solver.samples + 1;
    const bool all = job.output.trajectories == TrajectoryOutput::All;
    struct Kept {
      Model model;
      StepTrajectory step;
    };
    std::vector<std::unique_ptr<Kept>> kept(all ? n : 0);
    std::atomic<bool> aborted{false};
    arena.execute([&] {
      tbb::parallel_for(
          tbb::blocked_range<std::size_t>(0, n, 16),
          [&](const tbb::blocked_range<std::size_t>& r) {
            if (aborted.load(std::memory_order_relaxed) || stopped()) {
              aborted.store(true, std::memory_order_relaxed);
              return;
            }
            SpeedWorkspace& ws = workspaces.local();
            for (std::size_t i = r.begin(); i != r.end(); ++i) {
              Model model = make_model(set.design_at(begin + i));
              const SpeedResult s = sweep_evaluate(model, ws, stop);
              if (s.interrupted) return aborted.store(true, std::memory_order_relaxed);  // scan stopped mid-design
              record_result(c, i, s);
              if (all && s.feasible && s.V > 0 && std::isfinite(s.V)) {
                StepTrajectory step = simulate_step(model, s.V);
                kept[i] = std::make_unique<Kept>(Kept{std::move(model), std::move(step)});
              }
            }
            progress.add(r.size());
          },
          tbb::simple_partitioner());
    });
    if (aborted.load()) return false;
    if (all) {
      for (std::size_t i = 0; i < n; ++i)
        if (kept[i]) out.steps.append(begin + i, kept[i]->model, kept[i]->step);
    } else if (job.output.trajectories == TrajectoryOutput::Best) {
      // The chunk's best K: the sweep's best K are among the chunks' best, so assembly only
      // picks from what the chunks hold (stored in ascending index, like "all").
      std::vector<std::size_t> rows = best_rows(c, begin, std::size_t(std::max(job.output.best, 0)));
      std::sort(rows.begin(), rows.end());
      for (std::size_t i : rows) {
        const Model model = make_model(set.design_at(begin + i));
        out.steps.append(begin + i, model, simulate_step(model, c.V[i]));
      }
    }
    return true;
  }
};

// ---- sources and assembly ------------------------------------------------------------------

// Thrown out of an assembly stopped by the stop flag (the partial file is removed).
struct Stopped {};

// Where each chunk's results are: a partial file (a chunk file or a shard) and its first row.
// Chunk files are opened one at a time while read (a large sweep has thousands of them); shard
// files stay open.
struct ChunkSource {
  struct File {
    std::string path;
    std::vector<std::uint64_t> chunks;
    std::vector<double> chunk_seconds;
    std::vector<std::uint64_t> step_design;  // design index of each stored step, ascending
    std::string instruction_set;             // of the build(s) that computed its chunks
    bool keep_open = false;
    std::unique_ptr<PartialReader> reader;
  };
  struct Where {
    std::size_t file = 0;
    std::uint64_t row = 0;
    double seconds = 0.0;
  };
  ChunkPlan plan;
  const SweepMeta* meta = nullptr;  // the run's (the arrays of encoded steps)
  // Raw steps read as stored (StoredSteps, for a shard file: the chunks copied, not decoded),
  // their chunks verified on `verify_runner`'s threads.
  bool stored_steps = false;
  EncodeRunner verify_runner = serial_encode_runner();
  std::vector<File> files;
  std::map<std::uint64_t, Where> where;

  void add(File f) {
    std::uint64_t row = 0;
    for (std::size_t i = 0; i < f.chunks.size(); ++i) {
      const std::uint64_t c = f.chunks[i];
      where[c] = {files.size(), row, f.chunk_seconds.at(i)};
      row += plan.end(c) - plan.begin(c);
    }
    files.push_back(std::move(f));
  }
  // A verified reader (its info read); kept open for shards.
  void add(std::unique_ptr<PartialReader> r, bool keep_open) {
    File f;
    f.path = r->path();
    f.chunks = r->info().chunks;
    f.chunk_seconds = r->info().chunk_compute_seconds;
    f.keep_open = keep_open;
    f.step_design = r->step_designs();
    f.instruction_set = r->info().meta.instruction_set;
    if (keep_open) f.reader = std::move(r);
    add(std::move(f));
  }
  // A chunk this run wrote.
  void add_written(const std::string& path, const ChunkResult& c) {
    File f;
    f.path = path;
    f.chunks = {c.chunk};
    f.chunk_seconds = {c.compute_seconds};
    f.step_design = c.encoded ? c.encoded->design : c.steps.design;
    f.instruction_set = build_instruction_set();
    add(std::move(f));
  }
  // The builds that computed the chunks held, in chunk order (io/sweep_file.hpp: SweepMeta).
  std::string instruction_sets() const {
    std::vector<std::string> lists;
    for (const auto& [c, w] : where) lists.push_back(files[w.file].instruction_set);
    return join_instruction_sets(lists);
  }
  std::uint64_t steps_in(std::uint64_t c) const {
    const auto& d = files[where.at(c).file].step_design;
    return std::uint64_t(std::lower_bound(d.begin(), d.end(), plan.end(c)) - std::lower_bound(d.begin(), d.end(), plan.begin(c)));
  }
  double compute_seconds(std::uint64_t c) const { return where.at(c).seconds; }
  // The open trajectory chunks saved with chunk c's encoded steps (verified).
  std::vector<EncodedChunk> saved_open(std::uint64_t c) const {
    return PartialReader(files[where.at(c).file].path).read_encoded(*meta).open;
  }
  // Chunk c, verified (DamagedFile naming the file otherwise).
  void read(std::uint64_t c, ChunkResult& out) {
    const Where& w = where.at(c);
    File& f = files[w.file];
    if (!f.reader) f.reader = std::make_unique<PartialReader>(f.path);
    out.chunk = c;
    out.begin = plan.begin(c);
    f.reader->read_rows(w.row, plan.end(c) - plan.begin(c), plan.begin(c), out.columns);
    out.steps.clear();
    out.steps.n_samples = f.reader->info().meta.n_samples;
    out.encoded.reset();
    out.stored.reset();
    if (f.reader->info().encoded_steps) {
      out.encoded = f.reader->read_encoded(*meta);
    } else if (stored_steps) {
      out.stored.emplace();
      f.reader->read_stored_steps(plan.begin(c), plan.end(c), *out.stored, verify_runner);
    } else {
      f.reader->read_steps(plan.begin(c), plan.end(c), out.steps);
    }
    out.compute_seconds = w.seconds;
    if (!f.keep_open) f.reader.reset();
  }
};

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

// Writes the final sweep file from every chunk in `src`: copies, never recomputes.
// A sensitivity study's designs (design_set "sensitivity") also get the /sensitivity group,
// analysed from the statuses and V as they are copied; when the analysis fails (an output without
// variance) the file is written without it and the reason returned.
std::string assemble_final(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta,
                           ChunkSource& src, SweepTiming timing, double t_start_write, const std::atomic<bool>* stop,
                           bool replace) {
  const ChunkPlan plan = plan_of(meta);
  const auto traj = job.output.trajectories;
  const auto* study = job.sensitivity.present && !job.sweep.present() ? dynamic_cast<const PointDesignSet*>(&set) : nullptr;
  std::vector<std::int8_t> status;
  std::vector<double> V;
  std::string analysis_error;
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
      w.write(plan.begin(c), r.columns);
      if (study) {
        status.insert(status.end(), r.columns.status.begin(), r.columns.status.end());
        V.insert(V.end(), r.columns.V.begin(), r.columns.V.end());
      }
      if (traj == TrajectoryOutput::All && r.encoded) w.write_encoded_steps(*r.encoded);  // copied, not recompressed
      else if (traj == TrajectoryOutput::All) w.write_steps(r.steps);
      if (traj == TrajectoryOutput::Best) keep_best(best, r.steps, std::size_t(std::max(job.output.best, 0)));
    }
    if (traj == TrajectoryOutput::Best) {
      w.begin_steps(best.count());
      w.write_steps(best);
    }
    if (study) {
      try {
        const SensitivityResult res = analyse_sensitivity(job.sensitivity, study->points(), status, V);
        write_sensitivity_group(f, to_table(job.sensitivity, res));
      } catch (const InputError& e) {
        analysis_error = e.what();
      }
    }
    timing.write_seconds += now_seconds() - t_start_write;
    timing.run_seconds += now_seconds() - t_start_write;
    w.finish(timing);
  });
  return analysis_error;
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
    for (std::uint64_t c : chunks) {
      if (stop && stop->load()) throw Stopped{};
      src.read(c, r);
      w.write_chunk(r);
    }
    timing.write_seconds += now_seconds() - t_start_write;
    timing.run_seconds += now_seconds() - t_start_write;
    w.finish(timing);
  });
}


std::string describe_manifest(const std::optional<Manifest>& m) {
  if (!m) return "no MANIFEST";
  return "job " + (m->job_path.empty() ? std::string("?") : m->job_path) + ", fingerprint " + m->fingerprint +
         ", shard " + m->shard;
}

}  // namespace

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
  if (s.encode_seconds > 0) {
    std::snprintf(buf, sizeof buf, "; trajectories compressed by the workers in %.3g s", s.encode_seconds);
    line += buf;
  }
  if (s.chunk_write_seconds > 0) {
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

// ---- run ---------------------------------------------------------------------------------------

namespace {

// What a run writes: resolved once, before any work.
struct RunPlan {
  SweepMeta meta;
  ChunkPlan plan;
  SweepPart part;
  std::string out, dir, fp;
  std::vector<std::uint64_t> chunks;  // of this run (its shard's, or all)
};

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

// Stage 1: an existing output. With --resume, a finished run of this job and this part is done;
// a file of this job holding another part (a shard for a whole run, or the reverse) is refused.
bool output_already_done(const RunPlan& r, const SweepOptions& opt, SweepSummary& sum) {
  std::error_code ec;
  if (!fs::exists(r.out, ec) || opt.force) return false;
  if (opt.resume && read_root_string_attribute(r.out, "job_fingerprint") == r.fp) {
    const std::string kind = read_root_string_attribute(r.out, "kind").value_or("");
    const std::string shard = read_root_string_attribute(r.out, "shard").value_or(kind == "sweep" ? "whole" : "?");
    const bool mine = r.part.whole() ? kind == "sweep" && shard == "whole"
                                     : kind == "sweep_partial" && shard == r.part.text();
    if (!mine)
      throw InputError("output '" + r.out + "' holds " + (shard == "whole" ? std::string("the whole sweep") : "shard " + shard) +
                       " of this job, not " + (r.part.whole() ? std::string("the whole sweep") : "shard " + r.part.text()) +
                       ": refusing to take one for the other; choose another -o or use --force");
    if (is_owned_directory(r.dir)) {  // left by a run stopped right after its rename
      DirLock l(r.dir);
      remove_owned_directory(r.dir);
    }
    sum.chunks_total = sum.chunks_done = r.chunks.size();
    return true;
  }
  if (opt.resume)  // a finished file of another version: say so, naming both
    if (const auto v = read_root_string_attribute(r.out, "pipewalker_version"); v && *v != PIPEWALKER_VERSION)
      require_same_version(r.out, *v, kFileFormatVersion, "resume");
  throw InputError("output '" + r.out + "' exists; use --force to overwrite");
}

// Stage 2: the chunk directory: reused (--resume), refused, or started over (--force). Only a
// directory pipewalker made (its marker inside) is reused or emptied; the user's directory, or a
// symlink to one, is refused untouched. A damaged or missing MANIFEST, or another version's, is
// named; --force discards the run in pipewalker's own directory.
std::unique_ptr<DirLock> open_work_dir(const RunPlan& r, const Job& job, const SweepOptions& opt) {
  const std::string shard = shard_text(opt.shard_index, opt.shard_count);
  const Manifest mine{r.fp, job.path, shard, r.meta.n_designs, r.meta.chunk_size, PIPEWALKER_VERSION, kFileFormatVersion};
  std::unique_ptr<DirLock> lock;
  std::error_code ec;
  if (fs::exists(r.dir, ec) || fs::is_symlink(r.dir, ec)) {
    require_owned_directory(r.dir, opt.force ? "empty" : "resume in");
    lock = std::make_unique<DirLock>(r.dir);  // refused while another run writes it
    std::optional<Manifest> m;
    std::string damaged;
    try {
      m = read_manifest(r.dir);
    } catch (const InputError& e) {
      damaged = e.what();
    }
    const bool empty_own = damaged.empty() && !m && !has_chunk_files(r.dir);
    const bool versions_ok = m && m->pipewalker_version == PIPEWALKER_VERSION && m->format_version == kFileFormatVersion;
    const bool same = empty_own || (versions_ok && m->fingerprint == r.fp && m->n_designs == r.meta.n_designs &&
                                    m->chunk_size == r.meta.chunk_size && m->shard == shard);
    if (opt.resume && same) {
      // continue
    } else if (!opt.force) {
      if (!damaged.empty()) throw InputError(damaged);
      if (!m)
        throw InputError("'" + r.dir + "' holds chunk files but no MANIFEST (removed, or the run was killed while " +
                         "starting): which run they belong to is unknown; use --force to discard them");
      if (!versions_ok)
        require_same_version(manifest_path(r.dir), m->pipewalker_version, m->format_version,
                             opt.resume ? "resume" : "reuse");
      if (same)
        throw InputError("an interrupted run of this job is in '" + r.dir +
                         "': use --resume to continue or --force to start over");
      throw InputError("'" + r.dir + "' holds an interrupted run of a different job (" + describe_manifest(m) +
                       "; this job: " + job.path + ", fingerprint " + r.fp + ", shard " + shard + "): refusing to " +
                       (opt.resume ? "resume" : "overwrite") + "; use --force to discard it");
    } else {
      empty_owned_directory(r.dir, {"LOCK"});
    }
  } else {
    create_owned_directory(r.dir);
    lock = std::make_unique<DirLock>(r.dir);
  }
  write_manifest(r.dir, mine);
  return lock;
}

// Stage 3: the chunks an earlier run finished, each read in full and verified; a damaged one
// is named, removed and computed again. Returns the chunks still to compute.
std::vector<std::uint64_t> reuse_finished_chunks(const RunPlan& r, ChunkSource& src, SweepSummary& sum,
                                                 double& resumed_compute) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(r.dir))
    if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
  std::vector<std::uint64_t> todo;
  for (std::uint64_t c : r.chunks) {
    const std::string p = chunk_path(r.dir, c);
    if (!fs::exists(p, ec)) {
      todo.push_back(c);
      continue;
    }
    try {
      auto reader = std::make_unique<PartialReader>(p);
      const PartialInfo& info = reader->info();
      if (info.meta.fingerprint != r.meta.fingerprint)
        throw InputError("'" + p + "' belongs to a different job (fingerprint " + fingerprint_hex(info.meta.fingerprint) +
                         ", expected " + r.fp + "): use --force to discard '" + r.dir + "'");
      if (!info.chunk_file || info.part != r.part || info.chunks != std::vector<std::uint64_t>{c} ||
          info.meta.n_designs != r.meta.n_designs || info.meta.chunk_size != r.meta.chunk_size ||
          info.meta.trajectories != r.meta.trajectories || info.meta.n_samples != r.meta.n_samples)
        throw DamagedFile(p, "it is not chunk " + std::to_string(c) + " of this run");
      reader->verify(r.meta.chunk_size, r.meta);
      sum.skipped += r.plan.end(c) - r.plan.begin(c);
      resumed_compute += info.chunk_compute_seconds.at(0);
      src.add(std::move(reader), false);
    } catch (const DamagedFile& e) {
      std::fprintf(stderr, "pipewalker: %s: computing chunk %llu again\n", e.what(), static_cast<unsigned long long>(c));
      fs::remove(p, ec);
      todo.push_back(c);
    }
  }
  return todo;
}

// Stage 4: computes the chunks `todo`, each written to its chunk file in the background while
// the next is computed. Returns false when stopped.
bool compute_chunks(const Job& job, const DesignSet& set, const RunPlan& r, const std::vector<std::uint64_t>& todo,
                    const SweepOptions& opt, int threads, ChunkSource& src, SweepSummary& sum) {
  std::optional<tbb::global_control> allow;  // only to oversubscribe: -j above the core count
  if (threads > tbb::info::default_concurrency())
    allow.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<SpeedWorkspace> workspaces;
  std::uint64_t to_compute = 0;
  for (std::uint64_t c : todo) to_compute += r.plan.end(c) - r.plan.begin(c);
  const ProgressStart start{sum.n_designs, r.chunks.size(), r.chunks.size() - todo.size(), threads};
  Progress progress(opt.sharded() ? "sweep shard " + r.part.text() : "sweep", to_compute, opt.quiet, start);
  Evaluator ev{job, set, arena, workspaces, opt.stop, progress};
  // A whole run's "all" trajectories: each chunk's steps are encoded into the final file's HDF5
  // chunks right here, on the same threads; the chunk file keeps the encoded bytes. The chunks
  // are computed in order, so each one's first stored row is known: the steps of the chunks
  // before it (computed now or by an earlier run).
  std::optional<TrajectoryEncoder> encoder;
  if (r.part.whole() && job.output.trajectories == TrajectoryOutput::All)
    encoder.emplace(final_trajectory_arrays(r.meta), final_trajectory_codec(r.meta), arena);
  std::map<std::uint64_t, std::uint64_t> steps_of;  // chunk -> its steps
  for (const auto& [c, w] : src.where) steps_of[c] = src.steps_in(c);
  std::optional<std::uint64_t> last_encoded;
  // Two buffers: chunk c is written by a background task while chunk c+1 is computed.
  ChunkResult buf[2];
  int cur = 0;
  std::future<double> writing;  // seconds spent writing
  ChunkResult* pending = nullptr;
  auto join_write = [&] {
    if (!writing.valid()) return;
    const double w0 = now_seconds();
    sum.chunk_write_seconds += writing.get();  // rethrows a write error
    sum.write_seconds += now_seconds() - w0;   // the run waited this long
    src.add_written(chunk_path(r.dir, pending->chunk), *pending);
    sum.computed += pending->columns.size();
    pending = nullptr;
  };
  bool complete = true;
  for (std::uint64_t c : todo) {
    if (ev.stopped()) {
      complete = false;
      break;
    }
    ChunkResult& b = buf[cur];
    b.encoded.reset();
    const double t0 = now_seconds();
    const bool done = ev.run(r.plan.begin(c), r.plan.end(c), b);
    const double t1 = now_seconds();
    sum.compute_seconds += t1 - t0;
    if (!done) {
      complete = false;
      break;
    }
    if (encoder) {
      std::uint64_t first_row = 0;
      for (std::uint64_t k = 0; k < c; ++k) first_row += steps_of.at(k);  // every earlier chunk is done
      if (!(last_encoded && *last_encoded + 1 == c)) {  // continue from the chunk before's open rows
        if (c == 0)
          encoder->restore(0, {});
        else
          encoder->restore(first_row, src.saved_open(c - 1));
      }
      if (encoder->next_row() != first_row) throw std::logic_error("trajectory rows out of step");
      std::vector<std::int64_t> grid_index;
      b.encoded = encoder->encode(trajectory_rows(b.steps, first_row, r.meta, grid_index));
      b.encoded->design = b.steps.design;
      steps_of[c] = b.steps.count();
      b.steps.clear();
      last_encoded = c;
      sum.encode_seconds += now_seconds() - t1;
    }
    b.chunk = c;
    b.compute_seconds = t1 - t0;
    join_write();
    pending = &b;
    writing = std::async(std::launch::async, [&job, &r, &b] {
      const double w0 = now_seconds();
      write_chunk_file(chunk_path(r.dir, b.chunk), job, r.meta, r.part, b);
      return now_seconds() - w0;
    });
    cur ^= 1;
  }
  join_write();
  progress.finish();
  return complete;
}

}  // namespace

SweepSummary run_sweep(const Job& job, const SweepOptions& opt) {
  const double t_run = now_seconds();
  opt.validate();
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
  const bool complete = compute_chunks(job, set, r, todo, opt, threads, src, sum);
  sum.chunks_done = src.where.size();
  sum.designs_per_second = sum.compute_seconds > 0 ? double(sum.computed) / sum.compute_seconds : 0.0;
  if (!complete) {
    sum.interrupted = true;
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }

  // Stage 5: the output, assembled from the verified chunk files; then the chunk directory goes.
  const double t_write = now_seconds();
  const double total_compute = resumed_compute + sum.compute_seconds;
  SweepTiming timing;
  timing.threads = threads;
  timing.compute_seconds = total_compute;
  timing.write_seconds = sum.write_seconds;
  timing.run_seconds = t_write - t_run;  // the writer adds its share
  timing.designs_per_second = total_compute > 0 ? double(sum.n_designs) / total_compute : 0.0;
  try {
    if (r.part.whole())
      sum.analysis_error = assemble_final(r.out, job, set, r.meta, src, timing, t_write, opt.stop, opt.force);
    else
      assemble_shard(r.out, job, r.meta, r.part, r.chunks, src, timing, t_write, opt.stop, opt.force);
  } catch (const Stopped&) {  // chunks kept: --resume assembles again
    sum.interrupted = true;
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }
  sum.write_seconds += now_seconds() - t_write;
  src.files.clear();
  try {
    remove_owned_directory(r.dir);
  } catch (const std::exception& e) {  // the output is complete: a leftover directory is only untidy
    std::fprintf(stderr, "pipewalker: warning: could not remove '%s': %s\n", r.dir.c_str(), e.what());
  }
  sum.run_seconds = now_seconds() - t_run;
  return sum;
}

// ---- merge -------------------------------------------------------------------------------------

namespace {

std::vector<std::string> split_overrides(const std::string& s) {
  std::vector<std::string> v;
  if (s.empty()) return v;
  std::size_t p = 0;
  while (true) {
    auto q = s.find('\n', p);
    v.push_back(s.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return v;
}

}  // namespace

SweepSummary merge_shards(const MergeOptions& opt) {
  const double t_run = now_seconds();
  if (opt.shards.empty()) throw InputError("merge: no shard files given");
  std::error_code ec;
  if (fs::exists(opt.output, ec) && !opt.force)
    throw InputError("output '" + opt.output + "' exists; use --force to overwrite");

  // Read every shard's description; unfinished, damaged and unreadable ones are named.
  std::vector<PartialInfo> infos;
  std::vector<std::string> problems;
  for (const auto& p : opt.shards) {
    if (!fs::exists(p, ec)) {
      if (fs::exists(chunk_directory(p), ec))
        problems.push_back("shard '" + p + "' is unfinished: its interrupted run is in '" + chunk_directory(p) +
                           "' (continue it with pipewalker sweep ... --shard K/N --resume)");
      else
        problems.push_back("shard file '" + p + "' does not exist");
      continue;
    }
    try {
      // Another pipewalker version or file format is refused naming both, also when it cannot
      // be read as this version's shard at all.
      const auto versions = read_file_versions(p);
      const auto same_versions = [&] {
        if (versions && !versions->pipewalker_version.empty())
          require_same_version(p, versions->pipewalker_version, versions->format_version, "merge");
      };
      PartialInfo info;
      try {
        info = read_partial_info(p);
      } catch (const InputError&) {
        same_versions();
        throw;
      }
      same_versions();
      if (info.chunk_file || info.part.whole())
        problems.push_back("'" + p + "' is not a shard file (" + (info.chunk_file ? "a chunk file" : "a whole sweep") + ")");
      else
        infos.push_back(std::move(info));
    } catch (const InputError& e) {
      problems.push_back(e.what());
    }
  }
  auto fail = [&]() {
    std::string msg = "merge refused:";
    for (const auto& p : problems) msg += "\n  " + p;
    throw InputError(msg);
  };
  if (!problems.empty()) fail();

  // One job, one way of sharding it.
  const PartialInfo& first = infos[0];
  for (std::size_t i = 1; i < infos.size(); ++i) {
    const PartialInfo& s = infos[i];
    if (s.meta.fingerprint != first.meta.fingerprint)
      problems.push_back("'" + opt.shards[i] + "' is a shard of a different job (" + s.job_path + ", fingerprint " +
                         fingerprint_hex(s.meta.fingerprint) + ") than '" + opt.shards[0] + "' (" + first.job_path +
                         ", fingerprint " + fingerprint_hex(first.meta.fingerprint) + ")");
    else if (s.part.shard_count != first.part.shard_count || s.meta.chunk_size != first.meta.chunk_size ||
             s.meta.n_chunks != first.meta.n_chunks || s.meta.n_designs != first.meta.n_designs)
      problems.push_back("'" + opt.shards[i] + "' is shard " + s.part.text() + ", not of the same split as '" +
                         opt.shards[0] + "' (of " + std::to_string(first.part.shard_count) + ")");
  }
  if (!problems.empty()) fail();
  const int N = first.part.shard_count;
  std::map<int, std::size_t> by_index;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    auto [it, fresh] = by_index.emplace(infos[i].part.shard_index, i);
    if (!fresh)
      problems.push_back("duplicate shard " + infos[i].part.text() + ": '" + opt.shards[it->second] + "' and '" +
                         opt.shards[i] + "'");
  }
  std::string missing;
  for (int k = 1; k <= N; ++k)
    if (!by_index.count(k)) missing += (missing.empty() ? "" : ", ") + std::to_string(k) + "/" + std::to_string(N);
  if (!missing.empty()) problems.push_back("missing shard(s) " + missing);
  if (!problems.empty()) fail();

  // The job, from the text stored in the shards.
  const Job job = parse_job(first.job_text, first.job_path, split_overrides(first.job_overrides));
  if (job_fingerprint(job) != first.meta.fingerprint)
    throw InputError("'" + opt.shards[0] + "': stored job does not reproduce its fingerprint");
  const std::unique_ptr<DesignSet> set = check_sweep_design_set(job);
  const SweepMeta meta = make_meta(job, *set);
  const ChunkPlan plan = plan_of(meta);
  if (meta.n_chunks != first.meta.n_chunks || meta.chunk_size != first.meta.chunk_size)
    throw InputError("'" + opt.shards[0] + "' was cut into chunks differently (another pipewalker version?)");

  ChunkSource src;
  src.plan = plan;
  src.meta = &meta;
  SweepTiming timing;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const PartialInfo& s = infos[i];
    if (s.chunks != shard_chunks(plan, s.part.shard_index, N))
      problems.push_back("'" + opt.shards[i] + "' does not hold the chunks of shard " + s.part.text());
    timing.threads = std::max(timing.threads, s.threads);
    for (double x : s.chunk_compute_seconds) timing.compute_seconds += x;
  }
  if (!problems.empty()) fail();
  for (const auto& p : opt.shards) src.add(std::make_unique<PartialReader>(p), true);

  SweepSummary sum;
  sum.output = opt.output;
  sum.n_designs = meta.n_designs;
  sum.skipped = meta.n_designs;
  sum.chunks_total = sum.chunks_done = meta.n_chunks;
  sum.threads = timing.threads;
  const double t_write = now_seconds();
  timing.run_seconds = t_write - t_run;
  timing.designs_per_second = timing.compute_seconds > 0 ? double(meta.n_designs) / timing.compute_seconds : 0.0;
  // Every shard's data is verified as it is copied: a damaged shard refuses the merge (exit 2).
  try {
    sum.analysis_error = assemble_final(opt.output, job, *set, meta, src, timing, t_write, nullptr, opt.force);
  } catch (const DamagedFile& e) {
    throw InputError(std::string("merge refused: ") + e.what());
  }
  sum.write_seconds = now_seconds() - t_write;
  sum.run_seconds = now_seconds() - t_run;
  return sum;
}

}  // namespace pw
