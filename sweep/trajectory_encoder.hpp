// pipewalker/sweep/trajectory_encoder.hpp — a sweep's trajectories encoded in the worker threads.
//
// The evaluation hands each chunk's steps over in stored order; their HDF5 chunks (whole designs,
// io/stacked_chunks.hpp) are compressed as tasks on the same TBB arena as the evaluation; the
// writer puts the finished bytes into the output (H5Dwrite_chunk) and the chunk file records where
// (io/encoded_steps.hpp): compression runs on every core, the single writer at disk speed.
#pragma once

#include <cstdint>
#include <vector>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/task_arena.h>

#include "io/encoded_steps.hpp"
#include "io/stacked_chunks.hpp"

namespace pw {

class TrajectoryEncoder {
 public:
  TrajectoryEncoder(std::vector<StackedArray> arrays, const ChunkCodec& codec, tbb::task_arena& arena);

  const std::vector<StackedArray>& arrays() const { return chunker_.arrays(); }
  const ChunkCodec& codec() const { return chunker_.codec(); }
  std::uint64_t next_row() const { return chunker_.next_row(); }

  // Continues after `first_row` stored rows, from the rows before it (at least rows_open_at(
  // first_row) of them, ending at first_row: computed again by a resume).
  void restore_rows(std::uint64_t first_row, const StackedRows& before);
  std::uint64_t rows_open_at(std::uint64_t first_row) const { return chunker_.rows_open_at(first_row); }

  // Encodes rows [next_row(), next_row() + rows.count) on the arena's threads: the chunks they
  // complete (the open rows after them stay here, not saved: a resume computes them again).
  EncodedSteps encode(const StackedRows& rows);

  // The open rows as the datasets' edge chunks (the final codec), one task an array on the
  // arena's threads: after the last rows.
  std::vector<EncodedChunk> edge_chunks();

  // CPU time of encoding the file's chunks so far (not the edge chunks), summed
  // over the threads that ran it [s]: what compressing the data alone costs, whatever else shared
  // the cores meanwhile (bench/trajectory_write.sh's e2e/cpu).
  double cpu_seconds() const;

 private:
  StackedChunker chunker_;
  tbb::task_arena& arena_;
  tbb::enumerable_thread_specific<ChunkScratch> scratch_;
  tbb::enumerable_thread_specific<double> cpu_seconds_{0.0};  // per thread
};

}  // namespace pw
