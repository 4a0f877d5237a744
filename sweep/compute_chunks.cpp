// pipewalker/sweep/compute_chunks.cpp — stage 4 of a run: the chunks evaluated in parallel, each written to its chunk file in the background.
#include "sweep/run_stages.hpp"

#include <algorithm>
#include <filesystem>
#include <cmath>
#include <future>
#include <map>
#include <memory>
#include <optional>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "core/model.hpp"
#include "core/speed_limit.hpp"
#include "core/step.hpp"
#include "io/large_buffer.hpp"
#include "sweep/evaluate.hpp"
#include "sweep/progress.hpp"
#include "sweep/trajectory_encoder.hpp"
#include "sweep/test_hook.hpp"

namespace pw::sweep_run {
namespace fs = std::filesystem;

namespace {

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

// Evaluates chunk [begin, end) into out.columns, and the steps the output keeps ("all": every
// design with a step; "best": the chunk's best), each with the model it was evaluated with.
// Returns false when stopped before the end.
bool evaluate_chunk(Evaluator& ev, const Job& job, const DesignSet& set, const std::atomic<bool>* stop,
                    Progress& progress, std::uint64_t begin, std::uint64_t end, ChunkResult& out) {
  const std::size_t n = std::size_t(end - begin);
  SweepColumns& c = out.columns;
  out.begin = begin;
  const bool all = job.output.trajectories == TrajectoryOutput::All;
  if (!all) out.steps.clear();  // "all" resizes its rows below: the memory of the chunk before kept, not zeroed again
  out.steps.n_samples = job.design.solver.samples + 1;
  // "all": the model of each design with a step (its worst scenario's, the one its V is from)
  std::vector<std::unique_ptr<Model>> models(all ? n : 0);
  Evaluator::OnResult keep;
  if (all)
    keep = [&](std::size_t i, Model& model, const SpeedResult&) {
      if (c.feasible[i] && c.V[i] > 0 && std::isfinite(c.V[i])) models[i] = std::make_unique<Model>(std::move(model));
    };
  const bool done = ev.run(begin, n, set.designs_in(begin, end), c, stop, keep,
                           [&](std::size_t k) { progress.add(k); });
  if (!done) return false;
  if (all) {  // each step at its V (from the speed limit's tables) straight into its row of out.steps, rows in parallel
    std::vector<std::size_t> rows;
    for (std::size_t i = 0; i < n; ++i)
      if (models[i]) rows.push_back(i);
    out.steps.resize(rows.size(), job.design.solver.samples + 1);
    ev.arena().execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows.size(), 8), [&](const tbb::blocked_range<std::size_t>& b) {
        for (std::size_t r = b.begin(); r != b.end(); ++r) {
          const std::size_t i = rows[r];
          out.steps.set_row(r, begin + i, *models[i], c.V[i]);
          scaled_step(*models[i], c.V[i], out.steps.row(r), ev.workspace());  // a step that breaks off is stored as it is
          models[i].reset();
        }
      });
    });
  } else if (job.output.trajectories == TrajectoryOutput::Best) {
    // The chunk's best K: the sweep's best K are among the chunks' best, so assembly only
    // picks from what the chunks hold (stored in ascending index, like "all").
    std::vector<std::size_t> rows = best_rows(c, begin, std::size_t(std::max(job.output.best, 0)));
    std::sort(rows.begin(), rows.end());
    for (std::size_t i : rows) {  // in the worst scenario, as "all"
      const Model model = make_model(ev.scenarios().apply(set.design_at(begin + i), std::size_t(c.worst_scenario[i])));
      out.steps.append(begin + i, model, scaled_step(model, c.V[i], ev.workspace()));
    }
  }
  return true;
}


}  // namespace

// Stage 4: computes the chunks `todo`, each written to its chunk file (and, with `opening`, put
// in the output) in the background while the next is computed (on one thread: after it is
// computed). Returns false when stopped.
bool compute_chunks(const Job& job, const DesignSet& set, const RunPlan& r, const std::vector<std::uint64_t>& todo,
                    const SweepOptions& opt, int threads, ChunkSource& src, SweepSummary& sum, OpeningAssembly* opening) {
  if (opening && !std::is_sorted(todo.begin(), todo.end())) throw std::logic_error("chunks to compute out of order");
  Evaluator ev(threads, scenario_set(job));
  tbb::task_arena& arena = ev.arena();
  std::uint64_t to_compute = 0;
  for (std::uint64_t c : todo) to_compute += r.plan.end(c) - r.plan.begin(c);
  const ProgressStart start{sum.n_designs, r.chunks.size(), r.chunks.size() - todo.size(), threads};
  const std::string label(word(job.study));  // sweep, sensitivity, uncertainty
  Progress progress(opt.sharded() ? label + " shard " + r.part.text() : label, to_compute, opt.quiet, start);
  // A whole run's "all" trajectories: each chunk's steps are encoded into the final file's HDF5
  // chunks right here, on the same threads; the writer puts them into the output and the chunk
  // file records where. The chunks are computed in order, so each one's first stored row is
  // known: the steps of the chunks before it (computed now or by an earlier run).
  std::optional<TrajectoryEncoder> encoder;
  if (r.part.whole() && job.output.trajectories == TrajectoryOutput::All)
    encoder.emplace(final_trajectory_arrays(r.meta), final_trajectory_codec(r.meta), arena);
  std::map<std::uint64_t, std::uint64_t> steps_of;  // chunk -> its steps
  for (const auto& [c, w] : src.where) steps_of[c] = src.steps_in(c);
  std::optional<std::uint64_t> last_encoded;
  // With the encoder: the steps of the chunk being computed (25 MB for 512 designs of 100-sample
  // steps), one set for all chunks, since the writer writes their encoded bytes: memory touched
  // once, not once per buffer.
  StackedSteps steps;
  // Two buffers: chunk c is written by a background task while chunk c+1 is computed.
  const bool background = threads > 1;
  ChunkResult buf[2];
  int cur = 0;
  struct Written {
    double chunk_file = 0, output = 0;  // seconds writing the chunk file, putting it in the output
  };
  std::future<Written> writing;
  ChunkResult* pending = nullptr;
  auto join_write = [&] {
    if (!writing.valid()) return;
    const double w0 = now_seconds();
    const Written took = writing.get();  // rethrows a write error
    sum.chunk_write_seconds += took.chunk_file;
    sum.output_rows_seconds += took.output;
    sum.write_seconds += now_seconds() - w0;   // the run waited this long
    src.add_written(chunk_path(r.dir, pending->chunk), *pending);
    sum.computed += pending->columns.size();
    pending = nullptr;
  };
  bool complete = true;
  std::uint64_t chunks_written = 0;
  for (std::uint64_t c : todo) {
    if (opt.stop && opt.stop->load()) {
      complete = false;
      break;
    }
    ChunkResult& b = buf[cur];
    b.encoded.reset();
    advise_heap_huge_pages();  // the heap grown since the last chunk (io/large_buffer.hpp)
    if (encoder) std::swap(b.steps, steps);  // the one set of step rows (its memory kept)
    const double t0 = now_seconds();
    const bool done = evaluate_chunk(ev, job, set, opt.stop, progress, r.plan.begin(c), r.plan.end(c), b);
    const double t1 = now_seconds();
    sum.compute_seconds += t1 - t0;
    if (!done) {
      complete = false;
      break;
    }
    if (encoder) {
      std::uint64_t first_row = 0;
      for (std::uint64_t k = 0; k < c; ++k) first_row += steps_of.at(k);  // every earlier chunk is done
      if (c > 0 && !(last_encoded && *last_encoded + 1 == c)) {
        // continue from the open rows before: their steps computed again from the chunks before
        // (in src: a chunk this run computed is once its write is joined)
        join_write();
        if (opening) opening->get();  // its HDF5 calls done (the library is not thread-safe)
        arena.execute([&] { restore_open_rows(*encoder, first_row, c, src, set, job, r.meta); });  // on the run's threads
      }
      if (encoder->next_row() != first_row) throw std::logic_error("trajectory rows out of step");
      std::vector<std::int64_t> grid_index;
      b.encoded = encoder->encode(trajectory_rows(b.steps, first_row, r.meta, grid_index));
      b.encoded->design = b.steps.design;
      if (c + 1 == r.plan.n_chunks) b.encoded->edge = encoder->edge_chunks();  // the last rows: the edges too, in parallel
      steps_of[c] = b.steps.count();
      std::swap(b.steps, steps);  // the encoded bytes are what is written: the rows serve the next chunk
      last_encoded = c;
      sum.encode_seconds += now_seconds() - t1;
      sum.encode_cpu_seconds = encoder->cpu_seconds();
    }
    b.chunk = c;
    b.compute_seconds = t1 - t0;
    join_write();
    FinalAssembly* const assembly = opening ? opening->get() : nullptr;  // created meanwhile
    pending = &b;
    // With 2 or more threads the chunk is written by a writer thread of its own while the next
    // is computed; -j 1 is one thread: it is written right here (deferred: run by join_write).
    writing = std::async(background ? std::launch::async : std::launch::deferred,
                         [&job, &r, &b, &opt, assembly, written = ++chunks_written] {
      Written took;
      if (assembly && assembly->writes_chunk_files()) {  // into the output, then its chunk file refers to it there
        const ChunkWriteTimes t = assembly->add_computed(b);
        took.output = t.output;
        took.chunk_file = t.chunk_files;
      } else {
        const double w0 = now_seconds();
        write_chunk_file(chunk_path(r.dir, b.chunk), job, r.meta, r.part, b);
        const double w1 = now_seconds();
        took.chunk_file = w1 - w0;
        if (assembly) {  // its rows into the output from memory: no second read, no assembly after
          assembly->add_computed(b);
          took.output = now_seconds() - w1;
        }
      }
      test_hook(TestHookPoint::AfterChunk, written, opt.stop);  // tests only (sweep/test_hook.hpp)
      return took;
    });
    if (!background) join_write();
    cur ^= 1;
  }
  join_write();
  progress.finish();
  return complete;
}

}  // namespace pw::sweep_run
