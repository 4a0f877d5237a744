// pipewalker/sweep/run_stages.hpp — the stages of a sweep run (internal to sweep/: run.cpp,
// merge.cpp and the stage sources). A run is planned (RunPlan), finds its output and work
// directory (work_dir.cpp: stages 1-3), computes its chunks (compute_chunks.cpp: stage 4), and
// assembles the output from the chunk files (assemble.cpp: stage 5) through a ChunkSource
// (chunk_source.cpp), which merge also assembles from.
#pragma once

#include <atomic>
#include <cstdint>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/sweep_file.hpp"
#include "job/job.hpp"
#include "sweep/design_set.hpp"
#include "sweep/grid.hpp"
#include "sweep/run.hpp"

namespace pw::sweep_run {

double now_seconds();
const char* trajectories_name(TrajectoryOutput t);
std::string shard_text(int k, int n);  // "K/N", or "1/1" without sharding
SweepMeta make_meta(const Job& job, const DesignSet& set);
// An encode runner on `threads` TBB threads (the final file's trajectory chunks).
EncodeRunner tbb_encode_runner(int threads);
ChunkPlan plan_of(const SweepMeta& m);
// Chunks of shard K of N (all chunks without sharding).
std::vector<std::uint64_t> shard_chunks(const ChunkPlan& plan, int k, int n);
std::string chunk_path(const std::string& dir, std::uint64_t c);

// The better of two stored designs: higher V, then lower index (the order of "best").
inline bool better(double va, std::uint64_t ia, double vb, std::uint64_t ib) {
  return va > vb || (va == vb && ia < ib);
}

// What a run writes: resolved once, before any work.
struct RunPlan {
  SweepMeta meta;
  ChunkPlan plan;
  SweepPart part;
  std::string out, dir, fp;
  std::vector<std::uint64_t> chunks;  // of this run (its shard's, or all)
};
RunPlan plan_run(const Job& job, const DesignSet& set, const SweepOptions& opt);


// An exclusive lock on DIR/LOCK for the life of the run: two runs never share a chunk dir.
class DirLock {
 public:
  explicit DirLock(const std::string& dir);  // InputError while another run holds it
  ~DirLock();
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;

 private:
  int fd_ = -1;
};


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
    std::string part_file;                   // a chunk file's: the part file its trajectory chunks are in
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

  void add(File f);
  // A verified reader (its info read); kept open for shards.
  void add(std::unique_ptr<PartialReader> r, bool keep_open);
  // A chunk this run wrote.
  void add_written(const std::string& path, const ChunkResult& c);
  // The builds that computed the chunks held and, this build, the chunks `computed` (about to be
  // computed), in chunk order (io/sweep_file.hpp: SweepMeta).
  std::string instruction_sets(const std::vector<std::uint64_t>& computed = {}) const;
  std::uint64_t steps_in(std::uint64_t c) const;
  double compute_seconds(std::uint64_t c) const { return where.at(c).seconds; }
  // Chunk c, verified (DamagedFile naming the file otherwise).
  void read(std::uint64_t c, ChunkResult& out);
};


// ---- the stages ------------------------------------------------------------------------------

// Stage 1 (work_dir.cpp): an existing output. With --resume, a finished run of this job and this
// part is done; a file of this job holding another part (a shard for a whole run, or the
// reverse) is refused.
bool output_already_done(const RunPlan& r, const SweepOptions& opt, SweepSummary& sum);
// Stage 2 (work_dir.cpp): the chunk directory, reused, refused or started over; locked.
std::unique_ptr<DirLock> open_work_dir(const RunPlan& r, const Job& job, const SweepOptions& opt);
// Stage 3 (work_dir.cpp): the chunks an earlier run finished, verified; returns those to compute.
std::vector<std::uint64_t> reuse_finished_chunks(const RunPlan& r, ChunkSource& src, SweepSummary& sum,
                                                 double& resumed_compute);
// The steps of the `k` stored rows before the chunks from `c_end` on (trajectories "all": the
// steps of the chunks before c_end, all in `src`, in chunk order), computed again (open_rows.cpp)
// from each design's V and worst scenario as its chunk file holds them (verified): the step from
// the speed limit's tables at V, bit for bit the one the run stored. A resume continues the open
// HDF5 chunks with them, which chunk files do not keep. Of the k rows, only the last `k_steps`
// get their step arrays (the rest hold their design, V and values; their step rows are unset):
// the rows the per-sample arrays hold open.
StackedSteps steps_before(std::uint64_t c_end, std::uint64_t k, std::uint64_t k_steps, const ChunkSource& src,
                          const DesignSet& set, const Job& job);
// Continues `chunker` (a StackedChunker or a TrajectoryEncoder) after `rows` stored rows, the last
// of chunk c_end - 1, from the rows it holds open there computed again (steps_before).
template <class Chunker>
void restore_open_rows(Chunker& chunker, std::uint64_t rows, std::uint64_t c_end, const ChunkSource& src,
                       const DesignSet& set, const Job& job, const SweepMeta& meta) {
  const std::uint64_t k = chunker.rows_open_at(rows);
  // The per-sample arrays hold far fewer rows open (HDF5 chunks of 32 designs for 100-sample
  // steps) than the per-design ones (kSmallArrayChunkRows): only those rows' steps are needed.
  std::uint64_t k_steps = 0;
  for (const StackedArray& a : chunker.arrays())
    if (is_step_array(a.name)) k_steps = std::max<std::uint64_t>(k_steps, rows % a.chunk_rows);
  const StackedSteps before = steps_before(c_end, k, k_steps, src, set, job);
  std::vector<std::int64_t> grid_index;
  chunker.restore_rows(rows, trajectory_rows(before, rows - k, meta, grid_index));
}

class FinalAssembly;
struct OpeningAssembly;
// Stage 4 (compute_chunks.cpp): computes `todo`, each chunk written to its file in the
// background while the next is computed. Returns false when stopped. With `opening` (a whole
// run), each chunk also goes into the output, from memory.
bool compute_chunks(const Job& job, const DesignSet& set, const RunPlan& r, const std::vector<std::uint64_t>& todo,
                    const SweepOptions& opt, int threads, ChunkSource& src, SweepSummary& sum,
                    OpeningAssembly* opening = nullptr);
// A [sensitivity] study whose indices cannot be computed (an output without variance): nothing
// is written.
struct AnalysisFailed : InputError {
  using InputError::InputError;
};

// Stage 5 (assemble.cpp): the final file, its chunks put in in chunk order: each chunk computed
// by this run as it comes (add_computed: from memory, on the chunk writer's thread while the next
// chunk is computed), every other one from its verified chunk or shard file in `src` (copies,
// never recomputes); a sampled study's designs also get the study's group (AnalysisFailed
// otherwise). Created before the first chunk is computed (an output that cannot be written is
// found before any work); destroyed unfinished, it removes its partial file.
//
// A whole trajectories = "all" run (`run` given) writes each trajectory byte once: the output is
// written as part-NNNNNNNN.h5 in the run's chunk directory, and the assembly writes each chunk's
// file itself, after the chunk is in the output and durable there (fdatasync), recording where
// its trajectory chunks lie instead of their bytes. A chunk taken from an earlier run's file is
// recorded again, in this part file, and an earlier part file goes once no chunk file refers to
// it. Unfinished, this part file stays for --resume (the chunk files refer to it).
struct ChunkWriteTimes {
  double output = 0, chunk_files = 0;  // seconds putting chunks in the output, writing chunk files
};
class FinalAssembly {
 public:
  // `computed`: the chunks this run computes (add_computed), the others being in `src`.
  FinalAssembly(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta, ChunkSource& src,
                bool replace, const std::atomic<bool>* stop, const std::vector<std::uint64_t>& computed = {},
                const RunPlan* run = nullptr);
  ~FinalAssembly();
  FinalAssembly(const FinalAssembly&) = delete;
  FinalAssembly& operator=(const FinalAssembly&) = delete;
  // Whether this assembly writes the chunk files (a whole "all" run).
  bool writes_chunk_files() const;
  // Chunk r, computed now, after the chunks before it not yet in (from `src`); with
  // writes_chunk_files(), r's chunk file too (r.encoded then records where its chunks are).
  ChunkWriteTimes add_computed(ChunkResult& r);
  // The chunks left (from `src`), "best" steps, the study's group, the timing; then the file is
  // committed. Stopped when the stop flag is set.
  void finish(SweepTiming timing, double t_start_write);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
// A whole run's FinalAssembly, created on a thread of its own while the first chunk is computed
// (creating the output is some 10 ms of a run's start that nothing else waits for): get() waits
// for it, once, and rethrows what its creation threw. Whoever uses HDF5 meanwhile (not thread-
// safe) calls get() first: compute_chunks before it reads a chunk file or hands a chunk to the
// writer.
struct OpeningAssembly {
  std::future<std::unique_ptr<FinalAssembly>> creating;
  std::unique_ptr<FinalAssembly> assembly;
  FinalAssembly* get() {
    if (creating.valid()) assembly = creating.get();
    return assembly.get();
  }
};
// The whole of stage 5 at once (every chunk in `src`): merge.
void assemble_final(const std::string& out, const Job& job, const DesignSet& set, const SweepMeta& meta,
                           ChunkSource& src, SweepTiming timing, double t_start_write, const std::atomic<bool>* stop,
                           bool replace);
// Stage 5 of a shard: a shard file holding `chunks` from `src`.
void assemble_shard(const std::string& out, const Job& job, const SweepMeta& meta, const SweepPart& part,
                    const std::vector<std::uint64_t>& chunks, ChunkSource& src, SweepTiming timing,
                    double t_start_write, const std::atomic<bool>* stop, bool replace);

}  // namespace pw::sweep_run
