// pipewalker/io/encoded_steps.hpp — one chunk of a run's trajectories, already encoded: what a
// chunk file of a trajectories = "all" sweep holds instead of raw steps.
//
// The worker threads encode a chunk's steps into the final file's HDF5 chunks
// (io/stacked_chunks.hpp), and the writer puts them into the output being written (its part file,
// OUT.chunks/part-NNNNNNNN.h5). Each byte is written once: the chunk file records where each HDF5
// chunk lies in that part file, with its size, filter mask and Fletcher32, and a resume reads the
// chunks back from there, verified, into its own part file (nothing is compressed twice).
// The rows that continue into the next chunk (each array's open HDF5 chunk) are not kept: a
// resume computes those steps again from their verified designs and V (sweep/open_rows.cpp).
// Layout in the chunk file: group `encoded_steps` with attributes `first_row`, `n_rows` (the
// stored designs before this chunk and the ones it adds) and `part_file` (the part file's name,
// in the chunk file's directory), the dataset `design` (the rows' design indices), and the table
// `chunks`, uint64 [completed][6], one row per HDF5 chunk these rows complete, the arrays' rows one
// after another in the arrays' order, each array's in chunk order:
//   array, chunk (the array's index in trajectory_arrays, the chunk's index in its dataset),
//   address, size (its bytes in the part file), filter mask, Fletcher32 (the one it ends with);
// both datasets chunked with Fletcher32. One table, not four datasets an array: a chunk file is
// written every chunk, and each HDF5 dataset costs its creation.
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
  std::vector<std::uint64_t> design;    // [n_rows] the design index of each row (written as it is)
  // After the sweep's last rows (else empty): per stacked array its edge chunk through the final
  // pipeline (the open rows, zero-padded), encoded by the workers, or by the assembly from those
  // rows computed again when the last chunk comes from its file. Not in chunk files.
  std::vector<EncodedChunk> edge;
  // Where the completed chunks lie once they are in the output being written: its part file (a
  // name in the chunk directory) and per stacked array the byte address of each of runs[a].chunks.
  std::string part_file;
  std::vector<std::vector<std::uint64_t>> addresses;  // [array][completed chunk]
};

// Writes `steps` into group `encoded_steps` of `loc` (created): the references to its completed
// chunks (steps.part_file and addresses, required).
void write_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const EncodedSteps& steps);

// Reads group `encoded_steps` of `loc` back, verifying the datasets' checksums, the structure
// against `arrays`, and every completed chunk, read from the part file in `dir` (the chunk file's
// directory; a regular file of a part file's name, not a link): each of the size and Fletcher32
// recorded, its own Fletcher32 right, and its filter mask against `codec` (the arrays' pipeline:
// 0, or deflate skipped for a chunk that did not shrink, stored at its raw size). Throws
// std::runtime_error naming what is wrong.
EncodedSteps read_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const ChunkCodec& codec,
                                const std::string& dir);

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
