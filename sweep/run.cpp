#include "sweep/run.hpp"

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

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/progress.hpp"

namespace pw {
namespace fs = std::filesystem;

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

const char* trajectories_name(TrajectoryOutput t) {
  return t == TrajectoryOutput::None ? "none" : t == TrajectoryOutput::Best ? "best" : "all";
}

std::string shard_text(int k, int n) { return n > 0 ? std::to_string(k) + "/" + std::to_string(n) : "1/1"; }

SweepMeta make_meta(const Job& job, const SweepGrid& grid) {
  SweepMeta m;
  m.fingerprint = job_fingerprint(job);
  const ChunkPlan plan = plan_chunks(grid.size(), job.output.trajectories, job.design.solver.samples);
  m.n_designs = plan.n_designs;
  m.chunk_size = plan.chunk_size;
  m.n_chunks = plan.n_chunks;
  for (const auto& a : grid.axes()) m.axes.push_back({a.key, a.values});
  m.mode = job.design.solver.mode == SpeedMode::Exact ? "exact" : "scan";
  m.trajectories = trajectories_name(job.output.trajectories);
  return m;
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

void fsync_path(const std::string& path, bool directory) {
  int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// ---- the chunk directory's manifest ---------------------------------------------------------

struct Manifest {
  std::string fingerprint, job_path, shard;
  std::uint64_t n_designs = 0, chunk_size = 0;
};

std::string manifest_path(const std::string& dir) { return (fs::path(dir) / "MANIFEST").string(); }

void write_manifest(const std::string& dir, const Manifest& m) {
  const std::string path = manifest_path(dir), tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << "pipewalker sweep chunks\n"
        << "job_fingerprint " << m.fingerprint << "\n"
        << "n_designs " << m.n_designs << "\n"
        << "chunk_size " << m.chunk_size << "\n"
        << "shard " << m.shard << "\n"
        << "job_path " << m.job_path << "\n";
    if (!out) throw std::runtime_error("cannot write " + tmp);
  }
  fsync_path(tmp, false);
  fs::rename(tmp, path);
  fsync_path(dir, true);
}

std::optional<Manifest> read_manifest(const std::string& dir) {
  std::ifstream in(manifest_path(dir));
  if (!in) return std::nullopt;
  std::string line;
  if (!std::getline(in, line) || line != "pipewalker sweep chunks") return std::nullopt;
  Manifest m;
  while (std::getline(in, line)) {
    auto sp = line.find(' ');
    if (sp == std::string::npos) continue;
    std::string k = line.substr(0, sp), v = line.substr(sp + 1);
    if (k == "job_fingerprint") m.fingerprint = v;
    else if (k == "n_designs") m.n_designs = std::stoull(v);
    else if (k == "chunk_size") m.chunk_size = std::stoull(v);
    else if (k == "shard") m.shard = v;
    else if (k == "job_path") m.job_path = v;
  }
  return m;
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

struct Evaluator {
  const Job& job;
  const SweepGrid& grid;
  tbb::task_arena& arena;
  tbb::enumerable_thread_specific<SpeedWorkspace>& workspaces;
  const std::atomic<bool>* stop;
  Progress& progress;

  bool stopped() const { return stop && stop->load(std::memory_order_relaxed); }

  // Evaluates [begin, end) into columns (and, for "all", the steps in index order). Returns
  // false when stopped before the end.
  bool run(std::uint64_t begin, std::uint64_t end, SweepColumns& c, StackedSteps* steps) {
    const std::size_t n = std::size_t(end - begin);
    c.resize(n);
    std::vector<std::unique_ptr<StepTrajectory>> traj(steps ? n : 0);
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
              const Design design = design_at(job.design, grid, begin + i);
              const SpeedResult s = sweep_evaluate(design, ws);
              record_result(c, i, s);
              if (steps && s.feasible && s.V > 0 && std::isfinite(s.V))
                traj[i] = std::make_unique<StepTrajectory>(simulate_step(make_model(design), s.V));
            }
            progress.add(r.size());
          },
          tbb::simple_partitioner());
    });
    if (aborted.load()) return false;
    if (steps) {
      steps->clear();
      steps->n_samples = job.design.solver.samples + 1;
      for (std::size_t i = 0; i < n; ++i)
        if (traj[i]) steps->append(begin + i, *traj[i]);
    }
    return true;
  }
};

// ---- assembly ------------------------------------------------------------------------------

struct Candidate {
  double V;
  std::uint64_t index;
};
struct Better {
  bool operator()(const Candidate& a, const Candidate& b) const {
    return a.V > b.V || (a.V == b.V && a.index < b.index);
  }
};

// The K designs of highest V (ties: lower index first), streamed chunk by chunk.
class TopK {
 public:
  explicit TopK(std::size_t k) : k_(k) {}
  void offer(std::uint64_t begin, const SweepColumns& c) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      if (!c.feasible[i] || !(c.V[i] > 0) || !std::isfinite(c.V[i])) continue;
      Candidate x{c.V[i], begin + i};
      if (heap_.size() < k_) heap_.push(x);
      else if (Better{}(x, heap_.top())) {
        heap_.pop();
        heap_.push(x);
      }
    }
  }
  std::vector<Candidate> sorted() {
    std::vector<Candidate> v;
    while (!heap_.empty()) {
      v.push_back(heap_.top());
      heap_.pop();
    }
    std::sort(v.begin(), v.end(), Better{});
    return v;
  }

 private:
  std::size_t k_;
  std::priority_queue<Candidate, std::vector<Candidate>, Better> heap_;  // worst on top
};

StackedSteps best_steps(const Job& job, const SweepGrid& grid, TopK& top) {
  StackedSteps s;
  s.n_samples = job.design.solver.samples + 1;
  for (const auto& c : top.sorted()) {
    const Model model = make_model(design_at(job.design, grid, c.index));
    s.append(c.index, simulate_step(model, c.V));
  }
  return s;
}

// Thrown out of an assembly stopped by the stop flag (the partial file is removed).
struct Stopped {};

// Where each chunk's results come from: chunk files, or shard files.
struct ChunkSource {
  virtual ~ChunkSource() = default;
  virtual std::uint64_t steps_in(std::uint64_t c) = 0;
  virtual void read(std::uint64_t c, SweepColumns& cols, StackedSteps* steps) = 0;
};

// Writes the final sweep file from every chunk of `plan`.
void assemble_final(const std::string& out, const Job& job, const SweepGrid& grid, const SweepMeta& meta,
                    ChunkSource& src, SweepTiming timing, double t_start_write, const std::atomic<bool>* stop) {
  const ChunkPlan plan = plan_of(meta);
  const auto traj = job.output.trajectories;
  // The design each stored step was computed for, as evaluated (its values go into /trajectories).
  auto design_of = [&](std::uint64_t linear) { return design_at(job.design, grid, linear); };
  write_file_atomically(out, true, [&](H5::H5File& f) {
    SweepFileWriter w(f, job, meta);
    if (traj == TrajectoryOutput::All) {
      std::uint64_t count = 0;
      for (std::uint64_t c = 0; c < plan.n_chunks; ++c) count += src.steps_in(c);
      w.begin_steps(count, job.design.solver.samples + 1, design_of);
    }
    TopK top(traj == TrajectoryOutput::Best ? std::size_t(std::max(job.output.best, 0)) : 0);
    SweepColumns cols;
    StackedSteps steps;
    for (std::uint64_t c = 0; c < plan.n_chunks; ++c) {
      if (stop && stop->load()) throw Stopped{};
      steps.clear();
      src.read(c, cols, traj == TrajectoryOutput::All ? &steps : nullptr);
      if (cols.size() != plan.end(c) - plan.begin(c)) throw std::runtime_error("chunk " + std::to_string(c) + " has the wrong size");
      w.write(plan.begin(c), cols);
      if (traj == TrajectoryOutput::All) w.write_steps(steps);
      if (traj == TrajectoryOutput::Best) top.offer(plan.begin(c), cols);
    }
    if (traj == TrajectoryOutput::Best) {
      StackedSteps b = best_steps(job, grid, top);
      w.begin_steps(b.count(), job.design.solver.samples + 1, design_of);
      w.write_steps(b);
    }
    timing.write_seconds += now_seconds() - t_start_write;
    timing.run_seconds += now_seconds() - t_start_write;
    w.finish(timing);
  });
}

struct ChunkDirSource : ChunkSource {
  std::string dir;
  std::map<std::uint64_t, ChunkHeader> headers;
  std::uint64_t steps_in(std::uint64_t c) override { return headers.at(c).n_steps; }
  void read(std::uint64_t c, SweepColumns& cols, StackedSteps* steps) override {
    read_chunk_file(chunk_path(dir, c), cols, steps);
  }
};

std::string describe_manifest(const std::optional<Manifest>& m) {
  if (!m) return "no MANIFEST";
  return "job " + (m->job_path.empty() ? std::string("?") : m->job_path) + ", fingerprint " + m->fingerprint +
         ", shard " + m->shard;
}

}  // namespace

// ---- options -----------------------------------------------------------------------------------

void SweepOptions::validate() const {
  if (threads < 0 || threads > 4096)
    throw InputError("-j: expected a number of threads >= 1 (0: all cores), got " + std::to_string(threads));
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

SweepGrid check_sweep_job(const Job& job) {
  if (!job.sweep.present())
    throw InputError(job.path + ": no [sweep] axes: nothing to sweep (expected [sweep] axes = [{ key = ..., values = [...] }, ...])");
  SweepGrid grid(job.sweep);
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
  if (s.chunk_write_seconds > 0) {
    std::snprintf(buf, sizeof buf, "; chunk files %.3g s, in the background", s.chunk_write_seconds);
    line += buf;
  }
  if (s.skipped > 0) line += "; " + std::to_string(s.skipped) + " designs reused from an earlier run";
  return line;
}

// ---- run ---------------------------------------------------------------------------------------

SweepSummary run_sweep(const Job& job, const SweepOptions& opt) {
  const double t_run = now_seconds();
  opt.validate();
  const SweepGrid grid = check_sweep_job(job);
  const SweepMeta meta = make_meta(job, grid);
  const ChunkPlan plan = plan_of(meta);
  const bool sharded = opt.sharded();
  const std::string out = opt.output.empty() ? default_sweep_output(job, opt.shard_index, opt.shard_count) : opt.output;
  const std::string dir = chunk_directory(out);
  const std::string fp = fingerprint_hex(meta.fingerprint);
  const std::string shard = shard_text(opt.shard_index, opt.shard_count);

  SweepSummary sum;
  sum.output = out;

  // Existing output: refused unless --force; with --resume, a finished run of this job is done.
  std::error_code ec;
  const bool dir_exists = fs::exists(dir, ec);
  if (fs::exists(out, ec) && !opt.force) {
    if (opt.resume && read_root_string_attribute(out, "job_fingerprint") == fp) {
      if (dir_exists) {  // left by a run stopped right after its rename
        DirLock l(dir);
        fs::remove_all(dir, ec);
      }
      sum.chunks_total = sum.chunks_done = shard_chunks(plan, opt.shard_index, opt.shard_count).size();
      sum.run_seconds = now_seconds() - t_run;
      return sum;
    }
    throw InputError("output '" + out + "' exists; use --force to overwrite");
  }

  // The chunk directory: reuse (--resume), refuse, or start over (--force).
  Manifest mine{fp, job.path, shard, meta.n_designs, meta.chunk_size};
  std::unique_ptr<DirLock> lock;
  if (dir_exists) {
    lock = std::make_unique<DirLock>(dir);  // refused while another run writes it
    auto m = read_manifest(dir);
    const bool empty_own = !m && !has_chunk_files(dir);
    const bool same = empty_own || (m && m->fingerprint == fp && m->n_designs == meta.n_designs &&
                                    m->chunk_size == meta.chunk_size && m->shard == shard);
    if (opt.resume && same) {
      // continue below
    } else if (!opt.force) {
      if (same)
        throw InputError("an interrupted run of this job is in '" + dir +
                         "': use --resume to continue or --force to start over");
      throw InputError("'" + dir + "' holds an interrupted run of a different job (" + describe_manifest(m) +
                       "; this job: " + job.path + ", fingerprint " + fp + ", shard " + shard +
                       "): refusing to " + (opt.resume ? "resume" : "overwrite") + "; use --force to discard it");
    } else {
      for (const auto& e : fs::directory_iterator(dir))
        if (e.path().filename() != "LOCK") fs::remove_all(e.path());
    }
  } else {
    fs::create_directories(dir);
    lock = std::make_unique<DirLock>(dir);
  }
  write_manifest(dir, mine);

  // Chunks of this run, and those already done.
  const std::vector<std::uint64_t> chunks = shard_chunks(plan, opt.shard_index, opt.shard_count);
  ChunkDirSource src;
  src.dir = dir;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".tmp") fs::remove(e.path(), ec);
  std::vector<std::uint64_t> todo;
  double resumed_compute = 0.0;
  for (std::uint64_t c : chunks) {
    const std::string p = chunk_path(dir, c);
    if (fs::exists(p, ec)) {
      auto h = read_chunk_header(p);
      if (h && h->fingerprint != meta.fingerprint)
        throw InputError("'" + p + "' belongs to a different job (fingerprint " + fingerprint_hex(h->fingerprint) +
                         ", expected " + fp + "): use --force to discard '" + dir + "'");
      if (h && h->chunk == c && h->begin == plan.begin(c) && h->end == plan.end(c)) {
        src.headers[c] = *h;
        sum.skipped += h->end - h->begin;
        resumed_compute += h->compute_seconds;
        continue;
      }
      fs::remove(p, ec);  // damaged: recompute
    }
    todo.push_back(c);
  }
  sum.chunks_total = chunks.size();
  for (std::uint64_t c : chunks) sum.n_designs += plan.end(c) - plan.begin(c);

  // Evaluate the missing chunks.
  const int threads = opt.threads > 0 ? opt.threads : tbb::info::default_concurrency();
  std::optional<tbb::global_control> allow;  // only to oversubscribe: -j above the core count
  if (threads > tbb::info::default_concurrency())
    allow.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
  tbb::task_arena arena(threads);
  sum.threads = threads;
  tbb::enumerable_thread_specific<SpeedWorkspace> workspaces;
  std::uint64_t to_compute = 0;
  for (std::uint64_t c : todo) to_compute += plan.end(c) - plan.begin(c);
  {
    Progress progress(sharded ? "sweep shard " + shard : "sweep", to_compute, opt.quiet);
    Evaluator ev{job, grid, arena, workspaces, opt.stop, progress};
    const bool all = job.output.trajectories == TrajectoryOutput::All;
    // Two buffers: chunk c is written by a background task while chunk c+1 is computed.
    struct Buffer {
      SweepColumns cols;
      StackedSteps steps;
      ChunkHeader header;
    };
    Buffer buf[2];
    int cur = 0;
    std::future<double> writing;  // seconds spent writing
    Buffer* pending = nullptr;
    auto join_write = [&] {
      if (!writing.valid()) return;
      const double w0 = now_seconds();
      sum.chunk_write_seconds += writing.get();  // rethrows a write error
      sum.write_seconds += now_seconds() - w0;   // the run waited this long
      src.headers[pending->header.chunk] = pending->header;
      sum.computed += pending->header.end - pending->header.begin;
      pending = nullptr;
    };
    for (std::uint64_t c : todo) {
      if (ev.stopped()) {
        sum.interrupted = true;
        break;
      }
      Buffer& b = buf[cur];
      const double t0 = now_seconds();
      const bool complete = ev.run(plan.begin(c), plan.end(c), b.cols, all ? &b.steps : nullptr);
      const double t1 = now_seconds();
      sum.compute_seconds += t1 - t0;
      if (!complete) {
        sum.interrupted = true;
        break;
      }
      b.header = ChunkHeader{meta.fingerprint, c, plan.begin(c), plan.end(c), all ? b.steps.count() : 0, t1 - t0};
      join_write();
      pending = &b;
      writing = std::async(std::launch::async, [&dir, &b, all] {
        const double w0 = now_seconds();
        write_chunk_file(chunk_path(dir, b.header.chunk), b.header, b.cols, all ? &b.steps : nullptr);
        return now_seconds() - w0;
      });
      cur ^= 1;
    }
    join_write();
    progress.finish();
  }
  sum.chunks_done = src.headers.size();
  sum.designs_per_second = sum.compute_seconds > 0 ? double(sum.computed) / sum.compute_seconds : 0.0;
  if (sum.interrupted) {
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }

  // Assemble the output from the chunks, then drop the chunk directory.
  const double t_write = now_seconds();
  double total_compute = resumed_compute + sum.compute_seconds;
  SweepTiming timing;
  timing.threads = threads;
  timing.compute_seconds = total_compute;
  timing.write_seconds = sum.write_seconds;
  timing.run_seconds = t_write - t_run;  // the writer adds its share
  timing.designs_per_second = total_compute > 0 ? double(sum.n_designs) / total_compute : 0.0;
  try {
    if (!sharded) {
      assemble_final(out, job, grid, meta, src, timing, t_write, opt.stop);
    } else {
      std::uint64_t n_steps = 0;
      for (std::uint64_t c : chunks) n_steps += src.headers.at(c).n_steps;
      write_file_atomically(out, true, [&](H5::H5File& f) {
        ShardFileWriter w(f, job, meta, opt.shard_index, opt.shard_count, chunks, sum.n_designs, n_steps,
                          job.design.solver.samples + 1);
        SweepColumns cols;
        StackedSteps steps;
        const bool all = job.output.trajectories == TrajectoryOutput::All;
        for (std::uint64_t c : chunks) {
          if (opt.stop && opt.stop->load()) throw Stopped{};
          steps.clear();
          src.read(c, cols, all ? &steps : nullptr);
          w.write_chunk(plan.begin(c), cols, all ? &steps : nullptr, src.headers.at(c).compute_seconds);
        }
        timing.write_seconds += now_seconds() - t_write;
        timing.run_seconds += now_seconds() - t_write;
        w.finish(timing);
      });
    }
  } catch (const Stopped&) {  // chunks kept: --resume assembles again
    sum.interrupted = true;
    sum.run_seconds = now_seconds() - t_run;
    return sum;
  }
  sum.write_seconds += now_seconds() - t_write;
  fs::remove_all(dir, ec);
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

struct ShardSource : ChunkSource {
  struct Where {
    ShardReader* reader;
    std::uint64_t row;
  };
  std::vector<std::unique_ptr<ShardReader>> readers;
  std::map<std::uint64_t, Where> where;
  ChunkPlan plan;
  std::uint64_t steps_in(std::uint64_t c) override {
    return where.at(c).reader->count_steps(plan.begin(c), plan.end(c));
  }
  void read(std::uint64_t c, SweepColumns& cols, StackedSteps* steps) override {
    const auto& w = where.at(c);
    w.reader->read_rows(w.row, plan.end(c) - plan.begin(c), cols);
    if (steps) w.reader->read_steps(plan.begin(c), plan.end(c), *steps);
  }
};

}  // namespace

SweepSummary merge_shards(const MergeOptions& opt) {
  const double t_run = now_seconds();
  if (opt.shards.empty()) throw InputError("merge: no shard files given");
  std::error_code ec;
  if (fs::exists(opt.output, ec) && !opt.force)
    throw InputError("output '" + opt.output + "' exists; use --force to overwrite");

  // Read every shard's description; unfinished and unreadable ones are named.
  std::vector<ShardInfo> infos;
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
      infos.push_back(read_shard_info(p));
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
  const ShardInfo& first = infos[0];
  for (std::size_t i = 1; i < infos.size(); ++i) {
    const ShardInfo& s = infos[i];
    if (s.meta.fingerprint != first.meta.fingerprint)
      problems.push_back("'" + opt.shards[i] + "' is a shard of a different job (" + s.job_path + ", fingerprint " +
                         fingerprint_hex(s.meta.fingerprint) + ") than '" + opt.shards[0] + "' (" + first.job_path +
                         ", fingerprint " + fingerprint_hex(first.meta.fingerprint) + ")");
    else if (s.shard_count != first.shard_count || s.meta.chunk_size != first.meta.chunk_size ||
             s.meta.n_chunks != first.meta.n_chunks || s.meta.n_designs != first.meta.n_designs)
      problems.push_back("'" + opt.shards[i] + "' is shard " + std::to_string(s.shard_index) + "/" +
                         std::to_string(s.shard_count) + ", not of the same split as '" + opt.shards[0] + "' (of " +
                         std::to_string(first.shard_count) + ")");
  }
  if (!problems.empty()) fail();
  const int N = first.shard_count;
  std::map<int, std::size_t> by_index;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    auto [it, fresh] = by_index.emplace(infos[i].shard_index, i);
    if (!fresh)
      problems.push_back("duplicate shard " + std::to_string(infos[i].shard_index) + "/" + std::to_string(N) + ": '" +
                         opt.shards[it->second] + "' and '" + opt.shards[i] + "'");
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
  const SweepGrid grid = check_sweep_job(job);
  const SweepMeta meta = make_meta(job, grid);
  const ChunkPlan plan = plan_of(meta);
  if (meta.n_chunks != first.meta.n_chunks || meta.chunk_size != first.meta.chunk_size)
    throw InputError("'" + opt.shards[0] + "' was cut into chunks differently (another pipewalker version?)");

  ShardSource src;
  src.plan = plan;
  SweepTiming timing;
  for (std::size_t i = 0; i < infos.size(); ++i) {
    const ShardInfo& s = infos[i];
    if (s.chunks != shard_chunks(plan, s.shard_index, N))
      problems.push_back("'" + opt.shards[i] + "' does not hold the chunks of shard " + std::to_string(s.shard_index) +
                         "/" + std::to_string(N));
    timing.threads = std::max(timing.threads, s.threads);
    for (double x : s.chunk_compute_seconds) timing.compute_seconds += x;
  }
  if (!problems.empty()) fail();
  for (std::size_t i = 0; i < infos.size(); ++i) {
    src.readers.push_back(std::make_unique<ShardReader>(opt.shards[i]));
    std::uint64_t row = 0;
    for (std::uint64_t c : infos[i].chunks) {
      src.where[c] = {src.readers.back().get(), row};
      row += plan.end(c) - plan.begin(c);
    }
  }

  SweepSummary sum;
  sum.output = opt.output;
  sum.n_designs = meta.n_designs;
  sum.skipped = meta.n_designs;
  sum.chunks_total = sum.chunks_done = meta.n_chunks;
  sum.threads = timing.threads;
  const double t_write = now_seconds();
  timing.run_seconds = t_write - t_run;
  timing.designs_per_second = timing.compute_seconds > 0 ? double(meta.n_designs) / timing.compute_seconds : 0.0;
  assemble_final(opt.output, job, grid, meta, src, timing, t_write, nullptr);
  sum.write_seconds = now_seconds() - t_write;
  sum.run_seconds = now_seconds() - t_run;
  return sum;
}

}  // namespace pw
