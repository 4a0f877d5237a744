// pipewalker/io/encoded_steps.hpp — one chunk of a run's trajectories, already encoded: what a
// chunk file of a trajectories = "all" sweep holds instead of raw steps.
//
// The worker threads encode a chunk's steps into the final file's HDF5 chunks
// (io/stacked_chunks.hpp), and the writer puts them into the output being written (its part file,
// OUT.chunks/part-NNNNNNNN.h5). Each byte is written once: the chunk file records where each HDF5
// chunk lies in that part file, with its size, filter mask and Fletcher32, and a resume reads the
// chunks back from there, verified, into its own part file (nothing is compressed twice).
// Layout in the chunk file: group `encoded_steps` with attributes `first_row`, `n_rows` (the
// stored designs before this chunk and the ones it adds) and `part_file` (the part file's name,
// in the chunk file's directory), the dataset `design` (the rows' design indices), and for each
// stacked array `<name>`:
//   `<name>.sizes`      uint64 [completed + 1]  bytes of each completed chunk, then of the open chunk (0: none)
//   `<name>.masks`      uint32 [completed + 1]  filter masks, same order
//   `<name>.addresses`  uint64 [completed]      byte address of each completed chunk in the part file
//   `<name>.fletcher32` uint32 [completed]      the Fletcher32 each completed chunk ends with
//   `<name>.bytes`      uint8  [open size]      the open chunk (rows that continue into the next chunk)
// `<name>.sizes` has attribute `first_chunk`. `.bytes` is contiguous and unfiltered (the open chunk
// carries its own Fletcher32), every other dataset chunked with Fletcher32.
#pragma once

#include "io/hdf5.hpp"  // the HDF5 C API (the one layer)

#include <cstdint>
#include <string>
#include <vector>

#include "io/stacked_chunks.hpp"

namespace pw {

struct EncodedSteps {
  std::uint64_t first_row = 0;          // stored designs before this chunk
  std::uint64_t n_rows = 0;             // stored designs this chunk adds
  std::vector<EncodedChunkRun> runs;    // per stacked array: the chunks these rows completed
  std::vector<EncodedChunk> open;       // per stacked array: the open chunk after them (saved_open_codec)
  std::vector<std::uint64_t> design;    // [n_rows] the design index of each row (written as it is)
  // After the sweep's last rows (else empty): per stacked array its edge chunk through the final
  // pipeline (the open rows, zero-padded), encoded by the workers too. Not in chunk files.
  std::vector<EncodedChunk> edge;
  // Where the completed chunks lie once they are in the output being written: its part file (a
  // name in the chunk directory) and per stacked array the byte address of each of runs[a].chunks.
  std::string part_file;
  std::vector<std::vector<std::uint64_t>> addresses;  // [array][completed chunk]
  std::uint64_t stored_bytes() const;   // of the completed chunks
};

// Writes `steps` into group `encoded_steps` of `loc` (created): the references to its completed
// chunks (steps.part_file and addresses, required) and its open chunks' bytes.
void write_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const EncodedSteps& steps);

// Reads group `encoded_steps` of `loc` back, verifying the datasets' checksums, the structure
// against `arrays`, and every chunk: the completed ones read from the part file in `dir` (the
// chunk file's directory; a regular file of a part file's name, not a link), each of the size and
// Fletcher32 recorded, and its own Fletcher32 right; every chunk's filter mask against `codec`
// (the arrays' pipeline: 0, or deflate skipped for a chunk that did not shrink, stored at its raw
// size; an open chunk, LZ4, 0). Throws std::runtime_error naming what is wrong. `completed`
// false: only the open chunks (runs and addresses left empty, the part file not opened).
EncodedSteps read_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const ChunkCodec& codec,
                                const std::string& dir, bool completed = true);

// The stacked arrays of a final file's /trajectories, in this order: speed, t, q,
// qdot, qddot, torque, foot, reaction, supporting (uint8), design_values (n_parameters
// columns), derived_values (5), grid_index (grid_rank columns, int64). The step arrays hold
// trajectory_chunk_rows designs per chunk, stored as float32 when `float32`; the small per-design
// ones 4096 (their chunks stay under 1.5 MB). (`design`, the dimension scale, is not among them:
// it keeps a fixed size, so that readers see a fixed dimension, and is written by HDF5 itself.)
std::vector<StackedArray> trajectory_arrays(int n_samples, std::size_t n_parameters, std::size_t grid_rank, bool float32);
inline constexpr std::uint64_t kSmallArrayChunkRows = 4096;

// The design index of each row held in `encoded_steps` (checksummed; ascending checked on read).
std::vector<std::uint64_t> read_encoded_design(hid_t loc);

// The part file the encoded steps in `loc` refer to ("" when not named).
std::string read_encoded_part_file(hid_t loc);

// True if `loc` has an `encoded_steps` group.
bool has_encoded_steps(hid_t loc);

}  // namespace pw
