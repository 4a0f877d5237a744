// pipewalker/io/encoded_steps.hpp — one chunk of a run's trajectories, already encoded: what a
// chunk file of a trajectories = "all" sweep holds instead of raw steps.
//
// The worker threads encode a chunk's steps into the final file's HDF5 chunks
// (io/stacked_chunks.hpp); the chunk file keeps those bytes, and the final file is assembled by
// copying them (checksums verified) with direct chunk writes — nothing is compressed twice.
// Layout in the chunk file: group `encoded_steps` with attributes `first_row`, `n_rows` (the
// stored designs before this chunk and the ones it adds) and for each stacked array `<name>`
// three datasets (besides `design`, the rows' design indices): `<name>.bytes` (uint8: the completed chunks' bytes, then the open chunk's),
// `<name>.sizes` (uint64: bytes of each completed chunk, then of the open chunk, 0 if none) and
// `<name>.masks` (uint32: filter masks, same order), `<name>.sizes` with attribute `first_chunk`.
// Each stored chunk carries its own Fletcher32 (checked on read, with every byte of `.bytes` in
// some chunk); `.bytes` is contiguous and unfiltered (written from the chunks where they are), every
// other dataset chunked with Fletcher32.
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
  std::uint64_t stored_bytes() const;   // of the completed chunks
};

// Writes `steps` into group `encoded_steps` of `loc` (created).
void write_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const EncodedSteps& steps);

// Reads group `encoded_steps` of `loc` back, verifying the datasets' checksums, the structure
// against `arrays`, every stored chunk's own Fletcher32 and its filter mask against `codec` (the
// arrays' pipeline: 0, or deflate skipped for a chunk that did not shrink, stored at its raw
// size; an open chunk, LZ4, 0); throws std::runtime_error naming what is wrong.
EncodedSteps read_encoded_steps(hid_t loc, const std::vector<StackedArray>& arrays, const ChunkCodec& codec);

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

// True if `loc` has an `encoded_steps` group.
bool has_encoded_steps(hid_t loc);

}  // namespace pw
