// pipewalker/io/hdf5_chunk_codec.hpp — one HDF5 chunk's stored bytes, made outside HDF5.
//
// HDF5 runs a chunk's bytes through the dataset's filter pipeline (in pipeline order) when it
// writes, and backwards when it reads. This file does the same encoding in plain C++ (zlib), so
// that worker threads can compress chunks in parallel and the single writer only stores finished
// bytes with H5Dwrite_chunk ("direct chunk write", HDF5 >= 1.10.3). The pipeline written here is
// the one of io/HDF5_LAYOUT.md's trajectory arrays, in this order:
//
//   1. shuffle   (H5Z_FILTER_SHUFFLE, optional): byte k of every element, then byte k+1, ...;
//                the nbytes % element_size trailing bytes are copied unchanged (H5Zshuffle.c).
//   2. deflate   (H5Z_FILTER_DEFLATE, optional): zlib compress2() at `level` into a buffer of
//                ceil(1.001 n) + 12 bytes (H5Zdeflate.c); if that overflows, HDF5 skips this
//                optional filter for the chunk and sets its bit in the filter mask — so do we.
//                (Or the same zlib stream format from libdeflate, or LZ4 instead: see below.)
//   3. fletcher32 (H5Z_FILTER_FLETCHER32, mandatory): HDF5's Fletcher-32 (H5checksum.c: 16-bit
//                words taken big-endian, sums folded every 360 words, an odd last byte as the
//                high byte of a word) of everything before it, appended as 4 bytes little-endian
//                (UINT32ENCODE in H5Zfletcher32.c). H5Dread verifies it (unless EDC is off).
//
// With zlib the encoded bytes are identical to what H5Dwrite produces through HDF5's own filters
// for the same dataset creation property list (tested); with libdeflate or LZ4 they decode to the
// same bytes (tested). Any HDF5 reader (h5py, xarray, h5dump; for LZ4 with the plugin) reads the
// chunks and verifies their checksums as usual.
#pragma once

#include "io/hdf5.hpp"  // the HDF5 C API (the one layer)

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

struct libdeflate_compressor;  // libdeflate.h

namespace pw {

// The compression filter of the pipeline (step 2).
enum class ChunkCompression : std::uint8_t {
  None,
  Deflate,  // H5Z_FILTER_DEFLATE ("gzip"): every HDF5 reader has it
  Lz4,      // H5Z-LZ4 (registered filter 32004; Debian's hdf5-filter-plugin, Python's hdf5plugin)
};
// Who produces the deflate stream. Both are zlib streams HDF5 inflates the same way; zlib's are
// byte for byte HDF5's own, libdeflate's differ in bytes (not in content) and come about twice
// as fast at level 1.
enum class DeflateEngine : std::uint8_t { Zlib, Libdeflate };

// H5Z-LZ4's id (hdf5-filter-plugin's H5Zlz4.c). Its chunk format: the raw size (8 bytes,
// big-endian), the block size (4 bytes, big-endian; one block here, the whole chunk), then per
// block its compressed size (4 bytes, big-endian) and LZ4 block data — the raw bytes when LZ4
// does not make the block smaller (compressed size = block size).
inline constexpr H5Z_filter_t kLz4FilterId = 32004;

// The filter pipeline of a chunked dataset (see above).
struct ChunkCodec {
  std::size_t element_size = 8;  // bytes per element of the file type (shuffle's cd_values[0])
  bool shuffle = true;
  ChunkCompression compression = ChunkCompression::Deflate;
  int level = 1;                 // deflate level 1..9
  DeflateEngine engine = DeflateEngine::Zlib;
  bool fletcher32 = true;

  // Bit of each filter in a chunk's filter mask (its position in the pipeline); -1 if absent.
  int shuffle_bit() const { return shuffle ? 0 : -1; }
  int compression_bit() const { return compression != ChunkCompression::None ? (shuffle ? 1 : 0) : -1; }
  int filter_count() const {
    return int(shuffle) + int(compression != ChunkCompression::None) + int(fletcher32);
  }
};

// One chunk as stored: the bytes after the pipeline, and the mask of filters skipped for it
// (bit i set: filter i of the pipeline was not applied), as H5Dwrite_chunk takes them.
struct EncodedChunk {
  std::vector<std::uint8_t> bytes;
  std::uint32_t filter_mask = 0;
};

// Per-thread scratch buffers of encode/decode (reused: no allocation per chunk once warm).
class ChunkScratch {
 public:
  ChunkScratch();
  ~ChunkScratch();
  ChunkScratch(const ChunkScratch&) = delete;
  ChunkScratch& operator=(const ChunkScratch&) = delete;
  std::vector<std::uint8_t> a, b;
  std::vector<std::uint8_t> gather;  // for callers assembling a chunk's raw bytes
  ::libdeflate_compressor* deflater(int level);  // one per level, made on first use

 private:
  ::libdeflate_compressor* deflaters_[13] = {};
};

// HDF5's Fletcher-32 checksum of `data` (H5_checksum_fletcher32).
std::uint32_t hdf5_fletcher32(std::span<const std::uint8_t> data);

// Encodes one chunk's raw bytes (its full chunk extent, row-major, in the file type's byte order
// — little-endian here) through `codec`'s pipeline into `out`.
void encode_chunk(const ChunkCodec& codec, std::span<const std::uint8_t> raw, EncodedChunk& out,
                  ChunkScratch& scratch);
EncodedChunk encode_chunk(const ChunkCodec& codec, std::span<const std::uint8_t> raw);

// The Fletcher-32 a stored chunk ends with (its last 4 bytes, little-endian; 4 bytes or more).
std::uint32_t stored_fletcher32(std::span<const std::uint8_t> stored);
// True if the stored chunk's Fletcher-32 matches its bytes (codec.fletcher32 required).
bool chunk_checksum_ok(std::span<const std::uint8_t> stored);

// Decodes a stored chunk back into `raw_size` bytes; throws std::runtime_error naming `what` if
// its checksum does not match or it does not inflate to exactly raw_size bytes.
std::vector<std::uint8_t> decode_chunk(const ChunkCodec& codec, const EncodedChunk& stored, std::size_t raw_size,
                                       const char* what = "chunk");

// ---- HDF5 glue ---------------------------------------------------------------------------------

// Sets `codec`'s pipeline on a dataset creation property list (chunking set by the caller).
void set_chunk_pipeline(hid_t dcpl, const ChunkCodec& codec);

// True if `dataset`'s filter pipeline is exactly `codec`'s (same filters, order, level): the only
// case in which encode_chunk's bytes may be stored into it.
bool chunk_pipeline_matches(hid_t dataset, const ChunkCodec& codec);

// For a program with HDF5's static library (the CLI): registers the program's own H5Z-LZ4
// filter (32004, the format above; H5Dwrite and H5Dread) and turns HDF5's plugin loading off.
// A plugin links the shared libhdf5: a second HDF5 library, with its own state, in the process.
// Call once, before any file is opened; throws if HDF5 refuses.
void use_own_lz4_filter();

// Stores an encoded chunk at chunk-aligned element `offset` (H5Dwrite_chunk). The chunk must
// hold the full chunk extent, also at the dataset's edge (elements past the extent are stored
// but never read).
void write_encoded_chunk(hid_t dataset, std::span<const hsize_t> offset, const EncodedChunk& chunk);

// The chunk at `offset` exactly as stored (H5Dread_chunk: no filter run, no checksum check).
EncodedChunk read_encoded_chunk(hid_t dataset, std::span<const hsize_t> offset);

}  // namespace pw
