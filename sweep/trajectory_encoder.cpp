#include "sweep/trajectory_encoder.hpp"

#include <time.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace pw {
namespace {

// CPU time of the calling thread [s].
double thread_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

TrajectoryEncoder::TrajectoryEncoder(std::vector<StackedArray> arrays, const ChunkCodec& codec, tbb::task_arena& arena)
    : chunker_(std::move(arrays), codec), arena_(arena) {}

void TrajectoryEncoder::restore_rows(std::uint64_t first_row, const StackedRows& before) {
  chunker_.restore_rows(first_row, before);
}

EncodedSteps TrajectoryEncoder::encode(const StackedRows& rows) {
  EncodedSteps out;
  out.first_row = rows.first;
  out.n_rows = rows.count;
  const std::size_t tasks = chunker_.add(rows);
  arena_.execute([&] {
    auto body = [&](const tbb::blocked_range<std::size_t>& r) {
      ChunkScratch& scratch = scratch_.local();
      const double c0 = thread_cpu_seconds();
      for (std::size_t t = r.begin(); t != r.end(); ++t) chunker_.encode(t, scratch);
      cpu_seconds_.local() += thread_cpu_seconds() - c0;
    };
    // one task at a time, in the chunker's order (the largest first): the threads end together
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks, 1), body, tbb::simple_partitioner());
  });
  out.runs = chunker_.take();
  return out;
}

std::vector<EncodedChunk> TrajectoryEncoder::edge_chunks() {
  std::vector<EncodedChunk> edge(arrays().size());
  arena_.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edge.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
      ChunkScratch& scratch = scratch_.local();
      for (std::size_t a = r.begin(); a != r.end(); ++a) chunker_.encode_open(a, chunker_.codec(), edge[a], scratch);
    });
  });
  return edge;
}

double TrajectoryEncoder::cpu_seconds() const {
  double s = 0.0;
  for (double t : cpu_seconds_) s += t;
  return s;
}

}  // namespace pw
