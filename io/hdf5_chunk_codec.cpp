#include "io/hdf5_chunk_codec.hpp"

#include "io/hdf5.hpp"

#include <libdeflate.h>
#include <lz4.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <cstring>
#include <stdexcept>
#include <string>

namespace pw {

namespace {

constexpr std::size_t kFletcherBytes = 4;

// H5Zshuffle.c: element i's byte k goes to k * n_elements + i; the remainder stays at the end.
// Elements [from, n) byte by byte (the reference, and what the vector loops leave).
void shuffle_tail(const std::uint8_t* src, std::size_t n, std::size_t size, std::size_t from, std::uint8_t* dst) {
  for (std::size_t k = 0; k < size; ++k) {
    const std::uint8_t* s = src + k;
    std::uint8_t* d = dst + k * n;
    for (std::size_t i = from; i < n; ++i) d[i] = s[i * size];
  }
}

#if defined(__SSE2__)
// 16 elements of 8 bytes at a time: a 16 x 8 byte transpose in registers (c-blosc's
// shuffle8_sse2 scheme: bytes, then 16-, 32- and 64-bit lanes interleaved), each of the 8 rows
// stored as 16 bytes. Returns the elements done (a multiple of 16).
std::size_t shuffle8_sse2(const std::uint8_t* src, std::size_t n, std::uint8_t* dst) {
  const std::size_t done = n / 16 * 16;
  for (std::size_t j = 0; j < done; j += 16) {
    __m128i a[8], b[8];
    for (int k = 0; k < 8; ++k) {
      a[k] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(src + j * 8 + std::size_t(k) * 16));
      b[k] = _mm_unpacklo_epi8(a[k], _mm_shuffle_epi32(a[k], 0x4e));  // bytes of its two elements interleaved
    }
    for (int k = 0, l = 0; k < 4; ++k, l += 2) {
      a[k * 2] = _mm_unpacklo_epi16(b[l], b[l + 1]);
      a[k * 2 + 1] = _mm_unpackhi_epi16(b[l], b[l + 1]);
    }
    for (int k = 0, l = 0; k < 4; ++k, ++l) {
      if (k == 2) l += 2;
      b[k * 2] = _mm_unpacklo_epi32(a[l], a[l + 2]);
      b[k * 2 + 1] = _mm_unpackhi_epi32(a[l], a[l + 2]);
    }
    for (int k = 0; k < 4; ++k) {
      a[k * 2] = _mm_unpacklo_epi64(b[k], b[k + 4]);
      a[k * 2 + 1] = _mm_unpackhi_epi64(b[k], b[k + 4]);
    }
    for (int k = 0; k < 8; ++k) _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + j + std::size_t(k) * n), a[k]);
  }
  return done;
}
#endif

void shuffle_bytes(const std::uint8_t* src, std::size_t nbytes, std::size_t size, std::uint8_t* dst) {
  const std::size_t n = nbytes / size;
  std::size_t from = 0;
#if defined(__SSE2__)
  if (size == 8) from = shuffle8_sse2(src, n, dst);  // float64, int64: the trajectories' arrays
#endif
  shuffle_tail(src, n, size, from, dst);
  if (nbytes > n * size) std::memcpy(dst + n * size, src + n * size, nbytes - n * size);  // (no memcpy of nothing: null pointers)
}

void unshuffle_bytes(const std::uint8_t* src, std::size_t nbytes, std::size_t size, std::uint8_t* dst) {
  const std::size_t n = nbytes / size;
  for (std::size_t k = 0; k < size; ++k) {
    const std::uint8_t* s = src + k * n;
    std::uint8_t* d = dst + k;
    for (std::size_t i = 0; i < n; ++i) d[i * size] = s[i];
  }
  if (nbytes > n * size) std::memcpy(dst + n * size, src + n * size, nbytes - n * size);  // (no memcpy of nothing: null pointers)
}

bool has_bit(std::uint32_t mask, int bit) { return bit >= 0 && (mask >> unsigned(bit)) & 1u; }

// HDF5's own error (h5::H5Error, with the OS's reason when HDF5 has one): a write error of the
// file being written names its path and reason (io/step_file.hpp: throw_write_error).
void check(herr_t r, const char* what) {
  if (r < 0) h5::fail(what);
}

}  // namespace

std::uint32_t hdf5_fletcher32(std::span<const std::uint8_t> bytes) {
  const std::uint8_t* data = bytes.data();
  std::size_t len = bytes.size() / 2;  // 16-bit words
  std::uint32_t sum1 = 0, sum2 = 0;
  while (len) {
    const std::size_t tlen = len > 360 ? 360 : len;  // most sums without overflow (H5checksum.c)
    len -= tlen;
    // H5checksum.c's loop, sum1 += w_i; sum2 += sum1, in closed form over the block so that the
    // words are independent: sum1 + W and sum2 + tlen sum1 + sum of (tlen - i) w_i. No partial
    // sum exceeds 32 bits (the 360), so the folds below see the same values.
    std::uint64_t W = 0, V = 0;
    for (std::size_t i = 0; i < tlen; ++i) {
      const std::uint64_t w = (std::uint64_t(data[2 * i]) << 8) | std::uint64_t(data[2 * i + 1]);
      W += w;
      V += (tlen - i) * w;
    }
    data += 2 * tlen;
    sum2 = std::uint32_t(sum2 + std::uint64_t(tlen) * sum1 + V);
    sum1 = std::uint32_t(sum1 + W);
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  if (bytes.size() % 2) {  // odd last byte: the high byte of a word
    sum1 += std::uint32_t(*data) << 8;
    sum2 += sum1;
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  sum1 = (sum1 & 0xffff) + (sum1 >> 16);
  sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  return (sum2 << 16) | sum1;
}

ChunkScratch::ChunkScratch() = default;
ChunkScratch::~ChunkScratch() {
  for (auto* d : deflaters_)
    if (d) libdeflate_free_compressor(d);
}
libdeflate_compressor* ChunkScratch::deflater(int level) {
  if (level < 1 || level > 12) throw std::invalid_argument("deflate level " + std::to_string(level));
  if (!deflaters_[level] && !(deflaters_[level] = libdeflate_alloc_compressor(level)))
    throw std::runtime_error("libdeflate: cannot allocate a compressor");
  return deflaters_[level];
}

namespace {
void put_be32(std::uint8_t* p, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) p[k] = std::uint8_t(v >> (8 * (3 - k)));
}
std::uint32_t get_be32(const std::uint8_t* p) {
  return (std::uint32_t(p[0]) << 24) | (std::uint32_t(p[1]) << 16) | (std::uint32_t(p[2]) << 8) | std::uint32_t(p[3]);
}
constexpr std::size_t kLz4Header = 12;  // raw size (8) + block size (4)
}  // namespace

void encode_chunk(const ChunkCodec& codec, std::span<const std::uint8_t> raw, EncodedChunk& out,
                  ChunkScratch& scratch) {
  out.filter_mask = 0;
  const std::uint8_t* cur = raw.data();
  std::size_t n = raw.size();
  // 1. shuffle (a no-op for 1-byte elements, as in HDF5)
  if (codec.shuffle && codec.element_size > 1) {
    scratch.a.resize(n);
    shuffle_bytes(cur, n, codec.element_size, scratch.a.data());
    cur = scratch.a.data();
  }
  // 2. compression
  if (codec.compression == ChunkCompression::Deflate) {
    // HDF5's output buffer; an overflow skips the (optional) filter for this chunk
    std::size_t cap = std::size_t(std::ceil(double(n) * double(1.001f)) + double(12.0f));
    scratch.b.resize(cap);
    bool fits = false;
    if (codec.engine == DeflateEngine::Zlib) {
      uLongf dst_n = uLongf(cap);
      const int status = compress2(scratch.b.data(), &dst_n, cur, uLong(n), codec.level);
      if (status != Z_OK && status != Z_BUF_ERROR)
        throw std::runtime_error("zlib compress2 failed (" + std::to_string(status) + ")");
      fits = status == Z_OK;
      cap = std::size_t(dst_n);
    } else {
      cap = libdeflate_zlib_compress(scratch.deflater(codec.level), cur, n, scratch.b.data(), cap);
      fits = cap > 0;
    }
    if (fits) {
      cur = scratch.b.data();
      n = cap;
    } else {
      out.filter_mask |= 1u << unsigned(codec.compression_bit());
    }
  } else if (codec.compression == ChunkCompression::Lz4) {
    if (n == 0 || n > std::size_t(LZ4_MAX_INPUT_SIZE)) throw std::runtime_error("LZ4: chunk size out of range");
    scratch.b.resize(kLz4Header + 4 + std::size_t(LZ4_compressBound(int(n))));
    std::uint8_t* d = scratch.b.data();
    for (int k = 0; k < 8; ++k) d[k] = std::uint8_t(std::uint64_t(n) >> (8 * (7 - k)));
    put_be32(d + 8, std::uint32_t(n));  // one block: the whole chunk
    int c = LZ4_compress_default(reinterpret_cast<const char*>(cur), reinterpret_cast<char*>(d + kLz4Header + 4), int(n),
                                 LZ4_compressBound(int(n)));
    if (c <= 0 || std::size_t(c) >= n) {  // not smaller: the raw block
      c = int(n);
      std::memcpy(d + kLz4Header + 4, cur, n);
    }
    put_be32(d + kLz4Header, std::uint32_t(c));
    cur = d;
    n = kLz4Header + 4 + std::size_t(c);
  }
  // the stored bytes, copied once (no zeros written first: a chunk's bytes are MBs a chunk file)
  out.bytes.clear();
  out.bytes.reserve(n + (codec.fletcher32 ? kFletcherBytes : 0));
  out.bytes.insert(out.bytes.end(), cur, cur + n);
  // 3. Fletcher-32 of everything before it, little-endian
  if (codec.fletcher32) {
    const std::uint32_t f = hdf5_fletcher32({out.bytes.data(), n});
    for (unsigned k = 0; k < 4; ++k) out.bytes.push_back(std::uint8_t(f >> (8 * k)));
  }
}

EncodedChunk encode_chunk(const ChunkCodec& codec, std::span<const std::uint8_t> raw) {
  EncodedChunk out;
  ChunkScratch scratch;
  encode_chunk(codec, raw, out, scratch);
  return out;
}

std::uint32_t stored_fletcher32(std::span<const std::uint8_t> stored) {
  if (stored.size() < kFletcherBytes) throw std::logic_error("a stored chunk shorter than its checksum");
  const std::size_t n = stored.size() - kFletcherBytes;
  std::uint32_t f = 0;
  for (unsigned k = 0; k < 4; ++k) f |= std::uint32_t(stored[n + k]) << (8 * k);
  return f;
}

bool chunk_checksum_ok(std::span<const std::uint8_t> stored) {
  if (stored.size() < kFletcherBytes) return false;
  return stored_fletcher32(stored) == hdf5_fletcher32(stored.first(stored.size() - kFletcherBytes));
}

std::vector<std::uint8_t> decode_chunk(const ChunkCodec& codec, const EncodedChunk& stored, std::size_t raw_size,
                                       const char* what) {
  std::span<const std::uint8_t> cur(stored.bytes);
  if (codec.fletcher32) {
    if (!chunk_checksum_ok(cur)) throw std::runtime_error(std::string(what) + ": Fletcher32 checksum mismatch (damaged)");
    cur = cur.first(cur.size() - kFletcherBytes);
  }
  std::vector<std::uint8_t> inflated;
  const bool compressed = codec.compression != ChunkCompression::None && !has_bit(stored.filter_mask, codec.compression_bit());
  auto bad = [&](const std::string& why) { return std::runtime_error(std::string(what) + ": " + why); };
  if (compressed && codec.compression == ChunkCompression::Deflate) {
    inflated.resize(raw_size);
    uLongf n = uLongf(raw_size);
    if (uncompress(inflated.data(), &n, cur.data(), uLong(cur.size())) != Z_OK || n != raw_size)
      throw bad("does not inflate to " + std::to_string(raw_size) + " bytes");
  } else if (compressed && codec.compression == ChunkCompression::Lz4) {
    if (cur.size() < kLz4Header + 4) throw bad("LZ4 chunk too short");
    std::uint64_t orig = 0;
    for (int k = 0; k < 8; ++k) orig = (orig << 8) | cur[std::size_t(k)];
    const std::uint32_t block = get_be32(cur.data() + 8), c = get_be32(cur.data() + kLz4Header);
    if (orig != raw_size || block != raw_size || kLz4Header + 4 + c != cur.size()) throw bad("LZ4 header does not match");
    inflated.resize(raw_size);
    const std::uint8_t* src = cur.data() + kLz4Header + 4;
    if (c == block) {
      std::memcpy(inflated.data(), src, raw_size);
    } else if (LZ4_decompress_safe(reinterpret_cast<const char*>(src), reinterpret_cast<char*>(inflated.data()), int(c),
                                   int(raw_size)) != int(raw_size)) {
      throw bad("does not decompress to " + std::to_string(raw_size) + " bytes");
    }
  } else {
    if (cur.size() != raw_size) throw bad("wrong size");
    inflated.assign(cur.begin(), cur.end());
  }
  if (codec.shuffle && codec.element_size > 1 && !has_bit(stored.filter_mask, codec.shuffle_bit())) {
    std::vector<std::uint8_t> raw(raw_size);
    unshuffle_bytes(inflated.data(), raw_size, codec.element_size, raw.data());
    return raw;
  }
  return inflated;
}

// ---- HDF5 glue ---------------------------------------------------------------------------------

void set_chunk_pipeline(hid_t dcpl, const ChunkCodec& codec) {
  if (codec.shuffle) check(H5Pset_shuffle(dcpl), "set shuffle");
  if (codec.compression == ChunkCompression::Deflate) check(H5Pset_deflate(dcpl, unsigned(codec.level)), "set deflate");
  if (codec.compression == ChunkCompression::Lz4) {
    const unsigned cd[1] = {0};  // block size: the plugin's default (more than any chunk here)
    check(H5Pset_filter(dcpl, kLz4FilterId, H5Z_FLAG_MANDATORY, 1, cd), "set the LZ4 filter (32004)");
  }
  if (codec.fletcher32) check(H5Pset_fletcher32(dcpl), "set fletcher32");
}

bool chunk_pipeline_matches(hid_t dataset, const ChunkCodec& codec) {
  const hid_t dcpl = H5Dget_create_plist(dataset);
  if (dcpl < 0) return false;
  bool ok = H5Pget_nfilters(dcpl) == codec.filter_count();
  int i = 0;
  auto expect = [&](H5Z_filter_t id, int level) {
    if (!ok) return;
    unsigned flags = 0, cd[8] = {};
    std::size_t ncd = 8;
    char name[64];
    const H5Z_filter_t got = H5Pget_filter2(dcpl, unsigned(i++), &flags, &ncd, cd, sizeof name, name, nullptr);
    ok = got == id && (level < 0 || (ncd >= 1 && cd[0] == unsigned(level)));
  };
  if (codec.shuffle) expect(H5Z_FILTER_SHUFFLE, -1);
  if (codec.compression == ChunkCompression::Deflate) expect(H5Z_FILTER_DEFLATE, codec.level);
  if (codec.compression == ChunkCompression::Lz4) expect(kLz4FilterId, -1);
  if (codec.fletcher32) expect(H5Z_FILTER_FLETCHER32, -1);
  if (ok && codec.shuffle) {  // shuffle's element size is the file type's size
    const hid_t t = H5Dget_type(dataset);
    ok = t >= 0 && H5Tget_size(t) == codec.element_size;
    if (t >= 0) H5Tclose(t);
  }
  H5Pclose(dcpl);
  return ok;
}

// ---- H5Z-LZ4 inside the program -----------------------------------------------------------------

namespace {
// The plugin's filter function (H5Zlz4.c), for H5Dwrite and H5Dread: forward, the chunk as one
// block of at most cd_values[0] bytes each (0: the plugin's 1 GiB), in the format above; reverse,
// any number of blocks. Returns the new size with *buf replaced (malloc'd, as HDF5 frees it), or
// 0 on failure (HDF5 then fails the read or write).
extern "C" std::size_t lz4_filter(unsigned flags, std::size_t cd_nelmts, const unsigned cd_values[], std::size_t nbytes,
                                  std::size_t* buf_size, void** buf) {
  const auto* in = static_cast<const std::uint8_t*>(*buf);
  std::uint8_t* out = nullptr;
  std::size_t out_n = 0;
  if (flags & H5Z_FLAG_REVERSE) {
    if (nbytes < kLz4Header) return 0;
    std::uint64_t raw = 0;
    for (int k = 0; k < 8; ++k) raw = (raw << 8) | in[k];
    const std::uint32_t block = get_be32(in + 8);
    if (block == 0 || raw > std::uint64_t(PTRDIFF_MAX)) return 0;
    out = static_cast<std::uint8_t*>(std::malloc(std::max<std::size_t>(std::size_t(raw), 1)));
    if (!out) return 0;
    auto fail = [&] {
      std::free(out);
      return std::size_t(0);
    };
    std::size_t at = kLz4Header;
    for (std::uint64_t done = 0; done < raw;) {
      const std::size_t want = std::size_t(std::min<std::uint64_t>(block, raw - done));
      if (nbytes - at < 4) return fail();
      const std::uint32_t c = get_be32(in + at);
      at += 4;
      if (c > nbytes - at) return fail();
      if (c == want) {  // stored raw
        std::memcpy(out + done, in + at, want);
      } else if (LZ4_decompress_safe(reinterpret_cast<const char*>(in + at), reinterpret_cast<char*>(out + done), int(c),
                                     int(want)) != int(want)) {
        return fail();
      }
      at += c;
      done += want;
    }
    out_n = std::size_t(raw);
  } else {
    std::size_t block = cd_nelmts > 0 && cd_values[0] > 0 ? cd_values[0] : std::size_t(1) << 30;
    block = std::min({block, std::max<std::size_t>(nbytes, 1), std::size_t(LZ4_MAX_INPUT_SIZE)});
    const std::size_t blocks = (nbytes + block - 1) / block;
    const std::size_t cap = kLz4Header + blocks * (4 + std::size_t(LZ4_compressBound(int(block))));
    out = static_cast<std::uint8_t*>(std::malloc(cap));
    if (!out) return 0;
    for (int k = 0; k < 8; ++k) out[k] = std::uint8_t(std::uint64_t(nbytes) >> (8 * (7 - k)));
    put_be32(out + 8, std::uint32_t(block));
    std::size_t at = kLz4Header;
    for (std::size_t done = 0; done < nbytes; done += block) {
      const std::size_t n = std::min(block, nbytes - done);
      int c = LZ4_compress_default(reinterpret_cast<const char*>(in + done), reinterpret_cast<char*>(out + at + 4), int(n),
                                   LZ4_compressBound(int(n)));
      if (c <= 0 || std::size_t(c) >= n) {  // not smaller: the raw block
        c = int(n);
        std::memcpy(out + at + 4, in + done, n);
      }
      put_be32(out + at, std::uint32_t(c));
      at += 4 + std::size_t(c);
    }
    out_n = at;
  }
  std::free(*buf);
  *buf = out;
  *buf_size = std::max<std::size_t>(out_n, 1);
  return out_n;
}
}  // namespace

void use_own_lz4_filter() {
  static const H5Z_class2_t lz4{H5Z_CLASS_T_VERS, kLz4FilterId, 1, 1, "lz4 (pipewalker)", nullptr, nullptr, lz4_filter};
  check(H5Zregister(&lz4), "register the LZ4 filter (32004)");
  check(H5PLset_loading_state(0), "turn HDF5's plugin loading off");
}

void write_encoded_chunk(hid_t dataset, std::span<const hsize_t> offset, const EncodedChunk& chunk) {
  check(H5Dwrite_chunk(dataset, H5P_DEFAULT, chunk.filter_mask, offset.data(), chunk.bytes.size(), chunk.bytes.data()),
        "write a chunk (H5Dwrite_chunk)");
}

EncodedChunk read_encoded_chunk(hid_t dataset, std::span<const hsize_t> offset) {
  hsize_t n = 0;
  check(H5Dget_chunk_storage_size(dataset, offset.data(), &n), "get a chunk's stored size");
  EncodedChunk c;
  c.bytes.resize(std::size_t(n));
  check(H5Dread_chunk(dataset, H5P_DEFAULT, offset.data(), &c.filter_mask, c.bytes.data()),
        "read a chunk (H5Dread_chunk)");
  return c;
}

}  // namespace pw
