// io/hdf5_chunk_codec: chunks encoded outside HDF5 are byte for byte what HDF5's own filter
// pipeline stores, H5Dread reads them back bit-exactly (checksums verified), and a damaged byte
// is detected — by H5Dread and by decode_chunk.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "io/hdf5.hpp"

#include "io/hdf5_chunk_codec.hpp"

namespace pw {
namespace {

namespace fs = std::filesystem;

class ChunkCodecTest : public ::testing::Test {
 protected:
  void SetUp() override {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // failures are expected in some tests
    path_ = (fs::temp_directory_path() / ("pw_chunk_codec_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5"))
                .string();
  }
  void TearDown() override { fs::remove(path_); }
  std::string path_;
};

// A chunked dataset of `dims` / `chunk` with the codec's pipeline.
hid_t make_dataset(hid_t file, const char* name, hid_t type, const std::vector<hsize_t>& dims,
                   const std::vector<hsize_t>& chunk, const ChunkCodec& codec) {
  h5::Handle space{H5Screate_simple(int(dims.size()), dims.data(), nullptr), "space"};
  h5::Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), "dcpl"};
  H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
  set_chunk_pipeline(dcpl, codec);
  return H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
}

// Trajectory-like doubles: smooth curves of a few legs, as the stacked step arrays hold.
std::vector<double> smooth_values(std::size_t n, double phase) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = 0.3 * std::sin(0.01 * double(i) + phase) + 1e-3 * double(i % 7);
  return v;
}

template <class T>
std::span<const std::uint8_t> bytes_of(const std::vector<T>& v) {
  return {reinterpret_cast<const std::uint8_t*>(v.data()), v.size() * sizeof(T)};
}

TEST_F(ChunkCodecTest, EncodesExactlyWhatHdf5StoresForStackedDoubles) {
  // (design, sample, leg, joint) = (70, 101, 8, 2), chunks of 32 designs: two full chunks and an
  // edge chunk of 6 designs (stored at the full chunk extent).
  const std::vector<hsize_t> dims{70, 101, 8, 2}, chunk{32, 101, 8, 2};
  const std::size_t row = 101 * 8 * 2;
  const std::vector<double> data = smooth_values(70 * row, 0.2);
  for (int level : {1, 6}) {
    ChunkCodec codec{.element_size = 8, .shuffle = true, .level = level, .fletcher32 = true};
    h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
    ASSERT_TRUE(file.valid());
    h5::Handle by_hdf5{make_dataset(file, "by_hdf5", H5T_IEEE_F64LE, dims, chunk, codec), "by_hdf5"};
    h5::Handle direct{make_dataset(file, "direct", H5T_IEEE_F64LE, dims, chunk, codec), "direct"};
    ASSERT_TRUE(chunk_pipeline_matches(by_hdf5, codec));
    ASSERT_GE(H5Dwrite(by_hdf5, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
    for (hsize_t j = 0; j < 3; ++j) {
      std::vector<double> raw(32 * row, 0.0);  // the edge chunk's tail: zeros, as HDF5 fills it
      const std::size_t rows = std::min<std::size_t>(32, 70 - j * 32);
      std::memcpy(raw.data(), data.data() + j * 32 * row, rows * row * sizeof(double));
      const EncodedChunk mine = encode_chunk(codec, bytes_of(raw));
      const std::vector<hsize_t> offset{j * 32, 0, 0, 0};
      const EncodedChunk stored = read_encoded_chunk(by_hdf5, offset);
      EXPECT_EQ(mine.filter_mask, stored.filter_mask) << "chunk " << j << ", level " << level;
      EXPECT_EQ(mine.bytes, stored.bytes) << "chunk " << j << ", level " << level;
      EXPECT_LT(mine.bytes.size(), raw.size() * sizeof(double));  // compressed
      write_encoded_chunk(direct, offset, mine);
      EXPECT_EQ(decode_chunk(codec, mine, raw.size() * sizeof(double)),
                std::vector<std::uint8_t>(bytes_of(raw).begin(), bytes_of(raw).end()));
    }
    std::vector<double> back(data.size(), -1.0);
    ASSERT_GE(H5Dread(direct, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0);
    EXPECT_EQ(std::memcmp(back.data(), data.data(), data.size() * sizeof(double)), 0);  // bit for bit
    // one design out of the middle of a chunk (a hyperslab read through the pipeline)
    std::vector<double> one(row);
    h5::Handle fspace{H5Dget_space(direct), "fspace"};
    const hsize_t start[4] = {37, 0, 0, 0}, count[4] = {1, 101, 8, 2};
    H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr);
    h5::Handle mspace{H5Screate_simple(4, count, nullptr), "mspace"};
    ASSERT_GE(H5Dread(direct, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, one.data()), 0);
    EXPECT_EQ(std::memcmp(one.data(), data.data() + 37 * row, row * sizeof(double)), 0);
  }
}

TEST_F(ChunkCodecTest, MatchesHdf5ForOddSizesBytesFloatsAndIncompressibleData) {
  std::mt19937_64 rng(7);
  h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
  // uint8 with an odd chunk size: shuffle is a no-op, Fletcher-32 takes an odd last byte
  {
    ChunkCodec codec{.element_size = 1, .shuffle = true, .level = 1, .fletcher32 = true};
    std::vector<std::uint8_t> v(7 * 101 * 3);  // 2121 bytes: odd
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::uint8_t((i / 13) % 2);
    h5::Handle ds{make_dataset(file, "u8", H5T_STD_U8LE, {7, 101, 3}, {7, 101, 3}, codec), "ds"};
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    const EncodedChunk stored = read_encoded_chunk(ds, std::vector<hsize_t>{0, 0, 0});
    EXPECT_EQ(encode_chunk(codec, bytes_of(v)).bytes, stored.bytes);
  }
  // random bytes: deflate cannot shrink them (zlib's stored blocks), and only Fletcher-32
  for (const ChunkCodec codec : {ChunkCodec{.element_size = 4, .shuffle = true, .level = 1, .fletcher32 = true},
                                 ChunkCodec{.element_size = 4, .shuffle = false, .compression = ChunkCompression::None, .fletcher32 = true}}) {
    std::vector<std::uint32_t> v(1001);
    for (auto& x : v) x = std::uint32_t(rng());
    const std::string name = "rand" + std::to_string(int(codec.compression));
    h5::Handle ds{make_dataset(file, name.c_str(), H5T_STD_U32LE, {1001}, {1001}, codec), "ds"};
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_UINT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    const EncodedChunk stored = read_encoded_chunk(ds, std::vector<hsize_t>{0});
    const EncodedChunk mine = encode_chunk(codec, bytes_of(v));
    EXPECT_EQ(mine.bytes, stored.bytes) << name;
    EXPECT_EQ(mine.filter_mask, stored.filter_mask) << name;
  }
  // float32 trajectories (the [output] precision = "float32" option)
  {
    ChunkCodec codec{.element_size = 4, .shuffle = true, .level = 1, .fletcher32 = true};
    std::vector<float> v(16 * 101 * 8 * 3);
    for (std::size_t i = 0; i < v.size(); ++i) v[i] = float(std::cos(0.003 * double(i)));
    h5::Handle ds{make_dataset(file, "f32", H5T_IEEE_F32LE, {16, 101, 8, 3}, {16, 101, 8, 3}, codec), "ds"};
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), 0);
    EXPECT_EQ(encode_chunk(codec, bytes_of(v)).bytes, read_encoded_chunk(ds, std::vector<hsize_t>{0, 0, 0, 0}).bytes);
  }
}

TEST_F(ChunkCodecTest, FletcherIsHdf5sAlgorithm) {
  // HDF5's variant by hand: "abcde" -> 16-bit words 0x6162 0x6364 (big-endian), then the odd
  // byte as 0x6500. Words: sum1 0x6162, 0xc4c6; sum2 0x6162, 0x12628 -> folded 0x2629. Odd byte:
  // sum1 0x129c6, sum2 0x14fef; folded sum1 0x29c7, sum2 0x4ff0.
  const std::string s = "abcde";
  const std::span<const std::uint8_t> b(reinterpret_cast<const std::uint8_t*>(s.data()), s.size());
  EXPECT_EQ(hdf5_fletcher32(b), 0x4ff029c7u);
  EXPECT_EQ(hdf5_fletcher32({}), 0u);
}

// H5checksum.c's loop as written there, word by word: the reference the closed form is held to.
std::uint32_t fletcher32_reference(const std::vector<std::uint8_t>& bytes) {
  const std::uint8_t* data = bytes.data();
  std::size_t len = bytes.size() / 2;
  std::uint32_t sum1 = 0, sum2 = 0;
  while (len) {
    std::size_t tlen = len > 360 ? 360 : len;
    len -= tlen;
    do {
      sum1 += (std::uint32_t(data[0]) << 8) | std::uint32_t(data[1]);
      data += 2;
      sum2 += sum1;
    } while (--tlen);
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  if (bytes.size() % 2) {
    sum1 += std::uint32_t(*data) << 8;
    sum2 += sum1;
    sum1 = (sum1 & 0xffff) + (sum1 >> 16);
    sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  }
  sum1 = (sum1 & 0xffff) + (sum1 >> 16);
  sum2 = (sum2 & 0xffff) + (sum2 >> 16);
  return (sum2 << 16) | sum1;
}

TEST_F(ChunkCodecTest, FletcherAndShuffleEqualTheirByteByByteForms) {
  std::mt19937_64 rng(20261218);  // the seed, for a failure's report
  // every length up to 2,000 bytes and some long ones, random bytes and all-0xff ones (the sums'
  // largest values, where a fold could differ)
  std::vector<std::size_t> lengths;
  for (std::size_t n = 0; n <= 2000; ++n) lengths.push_back(n);
  for (std::size_t n : {719u, 720u, 721u, 1440u, 65536u, 1048576u + 3u}) lengths.push_back(n);
  for (std::size_t n : lengths)
    for (int fill = 0; fill < 2; ++fill) {
      std::vector<std::uint8_t> v(n);
      for (auto& b : v) b = fill ? 0xff : std::uint8_t(rng());
      ASSERT_EQ(hdf5_fletcher32(v), fletcher32_reference(v)) << n << " bytes, fill " << fill;
    }
  // shuffle: element sizes 1 to 16, element counts around the vector loops' blocks of 16, and a
  // remainder of bytes past the last whole element
  for (std::size_t size = 1; size <= 16; ++size)
    for (std::size_t count : {0u, 1u, 15u, 16u, 17u, 31u, 32u, 33u, 100u, 1000u})
      for (std::size_t extra : {std::size_t(0), size / 2}) {
        std::vector<std::uint8_t> v(count * size + extra);
        for (auto& b : v) b = std::uint8_t(rng());
        std::vector<std::uint8_t> want(v.size());
        for (std::size_t k = 0; k < size; ++k)
          for (std::size_t i = 0; i < count; ++i) want[k * count + i] = v[i * size + k];
        std::copy(v.end() - std::ptrdiff_t(extra), v.end(), want.end() - std::ptrdiff_t(extra));
        const ChunkCodec codec{.element_size = size, .shuffle = true, .compression = ChunkCompression::None, .fletcher32 = false};
        const EncodedChunk e = encode_chunk(codec, v);
        ASSERT_EQ(e.bytes, size > 1 ? want : v) << "element size " << size << ", " << count << " elements, " << extra << " more bytes";
        if (!v.empty()) {
          ASSERT_EQ(decode_chunk(codec, e, v.size()), v) << size << " x " << count;
        }
      }
}

TEST_F(ChunkCodecTest, AFlippedByteIsDetectedByHdf5AndByDecode) {
  const ChunkCodec codec{.element_size = 8, .shuffle = true, .level = 1, .fletcher32 = true};
  const std::vector<double> data = smooth_values(32 * 101 * 16, 1.0);
  const EncodedChunk good = encode_chunk(codec, bytes_of(data));
  ASSERT_TRUE(chunk_checksum_ok(good.bytes));
  for (std::size_t where : {std::size_t(0), good.bytes.size() / 2, good.bytes.size() - 5, good.bytes.size() - 1}) {
    EncodedChunk bad = good;
    bad.bytes[where] ^= 0x10;
    EXPECT_FALSE(chunk_checksum_ok(bad.bytes)) << where;
    EXPECT_THROW(decode_chunk(codec, bad, data.size() * 8), std::runtime_error) << where;
    h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
    h5::Handle ds{make_dataset(file, "q", H5T_IEEE_F64LE, {32, 101, 8, 2}, {32, 101, 8, 2}, codec), "ds"};
    write_encoded_chunk(ds, std::vector<hsize_t>{0, 0, 0, 0}, bad);
    std::vector<double> back(data.size());
    EXPECT_LT(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0) << where;
    write_encoded_chunk(ds, std::vector<hsize_t>{0, 0, 0, 0}, good);  // the intact chunk reads
    EXPECT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0);
    EXPECT_EQ(back, data);
  }
}

// libdeflate's and LZ4's chunks differ in bytes from zlib's but H5Dread (HDF5's inflate, the
// H5Z-LZ4 plugin) gives back exactly the data, checksums verified; a damaged one is refused.
TEST_F(ChunkCodecTest, LibdeflateAndLz4ChunksReadBackThroughHdf5) {
  const std::vector<hsize_t> dims{40, 101, 8, 2}, chunk{32, 101, 8, 2};
  const std::size_t row = 101 * 8 * 2;
  std::vector<double> data = smooth_values(40 * row, 0.7);
  data[5] = std::nan("");
  data[6] = -0.0;
  const ChunkCodec codecs[] = {
      {.element_size = 8, .compression = ChunkCompression::Deflate, .level = 1, .engine = DeflateEngine::Libdeflate},
      {.element_size = 8, .compression = ChunkCompression::Deflate, .level = 6, .engine = DeflateEngine::Libdeflate},
      {.element_size = 8, .compression = ChunkCompression::Lz4},
  };
  h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
  int k = 0;
  for (const ChunkCodec& codec : codecs) {
    const std::string name = "ds" + std::to_string(k++);
    const hid_t id = make_dataset(file, name.c_str(), H5T_IEEE_F64LE, dims, chunk, codec);
    ASSERT_GE(id, 0) << name << ": the filter is not available (LZ4: Debian's hdf5-filter-plugin)";
    h5::Handle ds{id, name};
    ASSERT_TRUE(chunk_pipeline_matches(ds, codec)) << name;
    std::vector<EncodedChunk> encoded;
    for (hsize_t j = 0; j < 2; ++j) {
      std::vector<double> raw(32 * row, 0.0);
      const std::size_t rows = std::min<std::size_t>(32, 40 - j * 32);
      std::memcpy(raw.data(), data.data() + j * 32 * row, rows * row * sizeof(double));
      encoded.push_back(encode_chunk(codec, bytes_of(raw)));
      EXPECT_LT(encoded.back().bytes.size(), raw.size() * 8) << name;  // compressed
      EXPECT_EQ(decode_chunk(codec, encoded.back(), raw.size() * 8),
                std::vector<std::uint8_t>(bytes_of(raw).begin(), bytes_of(raw).end()));
      write_encoded_chunk(ds, std::vector<hsize_t>{j * 32, 0, 0, 0}, encoded.back());
    }
    std::vector<double> back(data.size());
    ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0) << name;
    EXPECT_EQ(std::memcmp(back.data(), data.data(), data.size() * 8), 0) << name;
    EncodedChunk bad = encoded[0];
    bad.bytes[bad.bytes.size() / 2] ^= 4;
    write_encoded_chunk(ds, std::vector<hsize_t>{0, 0, 0, 0}, bad);
    EXPECT_LT(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0) << name;
  }
}

// The program's own H5Z-LZ4 (use_own_lz4_filter, for the CLI's static HDF5) against the plugin:
// it reads what the plugin wrote through H5Dwrite in blocks of cd_values[0] bytes (some of them
// stored raw), writes the very same bytes, and refuses a damaged block. At the end the plugin
// is HDF5's again, for the other tests of this process.
TEST_F(ChunkCodecTest, TheProgramsOwnLz4FilterWritesAndReadsWhatThePluginDoes) {
  const std::vector<hsize_t> dims{5000}, chunk{2000};
  std::vector<double> data = smooth_values(5000, 0.4);
  std::uint64_t x = 12345;  // a stretch of noise: blocks LZ4 cannot make smaller, stored raw
  for (std::size_t i = 2100; i < 2400; ++i) data[i] = double(x = x * 6364136223846793005u + 1442695040888963407u);
  h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
  auto make = [&](const char* name) {
    h5::Handle space{H5Screate_simple(1, dims.data(), nullptr), "space"};
    h5::Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), "dcpl"};
    H5Pset_chunk(dcpl, 1, chunk.data());
    const unsigned block[1] = {1024};  // 16 blocks a chunk, the last one short
    H5Pset_filter(dcpl, kLz4FilterId, H5Z_FLAG_MANDATORY, 1, block);
    return H5Dcreate2(file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  };
  auto raw_chunk = [](hid_t ds, hsize_t at) {
    const hsize_t offset[1] = {at};
    return read_encoded_chunk(ds, offset).bytes;
  };
  {
    h5::Handle by_plugin{make("by_plugin"), "by_plugin (LZ4: Debian's hdf5-filter-plugin)"};
    ASSERT_GE(H5Dwrite(by_plugin, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
  }
  use_own_lz4_filter();
  unsigned state = 1;
  EXPECT_GE(H5PLget_loading_state(&state), 0);
  EXPECT_EQ(state, 0u);
  {
    h5::Handle by_plugin{H5Dopen2(file, "by_plugin", H5P_DEFAULT), "by_plugin"};
    h5::Handle own{make("own"), "own"};
    ASSERT_GE(H5Dwrite(own, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()), 0);
    for (const hid_t ds : {hid_t(by_plugin), hid_t(own)}) {
      std::vector<double> back(data.size());
      ASSERT_GE(H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0);
      EXPECT_EQ(std::memcmp(back.data(), data.data(), data.size() * 8), 0);
    }
    for (hsize_t at : {0, 2000, 4000}) EXPECT_EQ(raw_chunk(own, at), raw_chunk(by_plugin, at)) << "chunk at " << at;
    // a block's compressed size beyond the chunk: the read fails, nothing is made up
    EncodedChunk bad{raw_chunk(own, 0), 0};
    bad.bytes[12] ^= 0x40;
    const hsize_t origin[1] = {0};
    write_encoded_chunk(own, origin, bad);
    std::vector<double> back(data.size());
    EXPECT_LT(H5Dread(own, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0);
  }
  H5Zunregister(kLz4FilterId);
  H5PLset_loading_state(H5PL_ALL_PLUGIN);
}

TEST_F(ChunkCodecTest, PipelineMismatchIsRecognised) {
  h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
  const ChunkCodec gz1{.element_size = 8, .shuffle = true, .level = 1, .fletcher32 = true};
  h5::Handle ds{make_dataset(file, "q", H5T_IEEE_F64LE, {4, 3}, {4, 3}, gz1), "ds"};
  EXPECT_TRUE(chunk_pipeline_matches(ds, gz1));
  EXPECT_FALSE(chunk_pipeline_matches(ds, ChunkCodec{.element_size = 8, .shuffle = true, .level = 4}));
  EXPECT_FALSE(chunk_pipeline_matches(ds, ChunkCodec{.element_size = 8, .shuffle = false, .level = 1}));
  EXPECT_FALSE(chunk_pipeline_matches(ds, ChunkCodec{.element_size = 4, .shuffle = true, .level = 1}));
}

}  // namespace
}  // namespace pw
