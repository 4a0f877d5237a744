// pipewalker/io/stacked_chunks.hpp — per-design arrays stacked over designs (a sweep's
// /trajectories), cut into HDF5 chunks of many designs and encoded by whoever runs the tasks.
//
// Rows (one per stored design) arrive in order, a run of consecutive rows at a time (one chunk of
// the grid). Each array is chunked along its leading `design` dimension only, every chunk holding
// `chunk_rows` whole designs: chunk j of an array holds rows [j R, (j + 1) R). A run of rows
// completes some chunks; those become encode tasks (io/hdf5_chunk_codec: shuffle, deflate,
// Fletcher32) that worker threads run in parallel, and the writer stores the finished bytes with
// H5Dwrite_chunk. The rows of the last, unfinished chunk of each array stay "open" (raw, in the
// stored type) until later rows complete it; at the end it is the dataset's edge chunk,
// zero-padded to the full chunk. A resumed run continues exactly where the interrupted one stood
// from the open rows (restore_rows: a sweep computes them again): every stored byte is a pure
// function of the rows, whatever was interrupted.
//
// Why whole designs per chunk, R designs (trajectory_chunk_rows): every reader of trajectories
// asks for designs — one design's step (design_step, animation, plots) or a run of consecutive
// designs — never for one sample across all designs. A chunk of whole designs serves one design
// with one chunk per array (R designs decompressed, about 1 MiB per array at most, within HDF5's
// default 1 MiB chunk cache), and a slice of designs with consecutive chunks; R > 1 keeps the
// chunk index and the number of direct writes small (one chunk per R designs, not one per design).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "io/hdf5_chunk_codec.hpp"
#include "io/large_buffer.hpp"

namespace pw {

// The file type of a stacked array (little-endian); F32 stores doubles rounded to float.
enum class StackedType : std::uint8_t { F64, F32, I64, U8 };

struct StackedArray {
  std::string name;
  std::size_t row_values = 1;    // values per design: the product of the trailing dimensions
  StackedType type = StackedType::F64;
  std::uint64_t chunk_rows = 1;  // designs per HDF5 chunk (R)

  std::size_t stored_size() const;  // bytes per value in the file
  std::size_t memory_size() const;  // bytes per value in memory: double, int64_t or uint8_t
  std::size_t row_bytes() const { return row_values * stored_size(); }
  std::size_t chunk_bytes() const { return std::size_t(chunk_rows) * row_bytes(); }
  // The pipeline of this array: `base` with the element size of its stored type.
  ChunkCodec codec(const ChunkCodec& base) const;
};

// Designs per chunk for trajectory rows of `largest_row_bytes` (the widest array's design, e.g.
// reaction: (samples + 1) x 8 x 3 doubles): the largest power of two whose chunk stays within
// 1 MiB, between 1 and 1024. For the default 100 samples: 32 designs.
std::uint64_t trajectory_chunk_rows(std::size_t largest_row_bytes);

// Rows [first, first + count) of every array (in StackedChunker's array order), each contiguous
// and design-major in memory type; they must stay valid until take().
struct StackedRows {
  std::uint64_t first = 0, count = 0;
  std::vector<const void*> data;
};

// The chunks of one array completed by a run of rows: chunks [first_chunk, first_chunk + n).
struct EncodedChunkRun {
  std::uint64_t first_chunk = 0;
  std::vector<EncodedChunk> chunks;
};

class StackedChunker {
 public:
  // `codec`: the pipeline of every array (its element size set per array).
  StackedChunker(std::vector<StackedArray> arrays, const ChunkCodec& codec);

  const std::vector<StackedArray>& arrays() const { return arrays_; }
  const ChunkCodec& codec() const { return codec_; }
  std::uint64_t next_row() const { return next_; }  // rows taken so far

  // Takes the rows [next_row(), next_row() + rows.count); returns the number of encode tasks,
  // numbered largest first (run in that order, threads sharing them end together).
  std::size_t add(const StackedRows& rows);
  // Runs encode task `task` of the last add(); distinct tasks may run concurrently.
  void encode(std::size_t task, ChunkScratch& scratch);
  // After every task ran: the chunks completed, one run per array, and the open chunks advanced.
  std::vector<EncodedChunkRun> take();

  // Open chunk of array a: index and rows it holds (0: nothing open).
  std::uint64_t open_chunk(std::size_t a) const { return next_ / arrays_[a].chunk_rows; }
  std::uint64_t open_rows(std::size_t a) const { return next_ % arrays_[a].chunk_rows; }
  // The open chunks, encoded zero-padded through `codec`'s pipeline with each array's element
  // size (empty for an array with no open rows): with the dataset's codec, its edge chunks once
  // every row is in.
  std::vector<EncodedChunk> encode_open(const ChunkCodec& codec) const;
  std::vector<EncodedChunk> encode_open() const { return encode_open(codec_); }
  // The same for array a alone (`out` its encoded open chunk), with the caller's scratch: distinct
  // arrays may run concurrently.
  void encode_open(std::size_t a, const ChunkCodec& codec, EncodedChunk& out, ChunkScratch& scratch) const;
  // Continues after `next_row` rows from the rows that end there: `before` holds rows
  // [before.first, next_row), at least as many as the largest open_rows() there (a resume computes
  // those again: chunk files do not keep open chunks). The state is then the one an uninterrupted
  // chunker had after `next_row` rows.
  void restore_rows(std::uint64_t next_row, const StackedRows& before);
  // The rows restore_rows needs before `next_row`: the most any array holds open there.
  std::uint64_t rows_open_at(std::uint64_t next_row) const;

 private:
  struct Task {
    std::size_t array;
    std::uint64_t chunk;
  };
  // The raw bytes of chunk `chunk` of array a: from the open chunk and the pending rows.
  std::span<const std::uint8_t> chunk_bytes(std::size_t a, std::uint64_t chunk, ChunkScratch& scratch) const;
  void to_stored(std::size_t a, const void* src, std::uint64_t rows, std::uint8_t* dst) const;

  std::vector<StackedArray> arrays_;
  ChunkCodec codec_;
  std::uint64_t next_ = 0;
  // per array: chunk_bytes() raw, its first open_rows() rows set; the rest unset (never read:
  // zeros only where an open chunk is encoded as it is, in encode_open). Not zeroed ahead: that
  // was up to 12 ms of first-touched memory at the start of a run, with the other cores idle.
  std::vector<LargeBuffer<std::uint8_t>> open_;
  StackedRows pending_;
  std::vector<Task> tasks_;
  std::vector<EncodedChunkRun> done_;
};

}  // namespace pw
