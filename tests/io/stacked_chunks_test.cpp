// io/stacked_chunks: rows arriving in runs of any length are cut into chunks of whole designs;
// stored by direct chunk write they read back (H5Dread, checksums verified) equal to the rows,
// byte for byte what HDF5's own pipeline stores, and an interrupted sequence continued from its
// saved open chunks gives the same chunks as an uninterrupted one.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <hdf5.h>

#include "io/hdf5.hpp"

#include "io/encoded_steps.hpp"
#include "io/stacked_chunks.hpp"

namespace pw {
namespace {

namespace fs = std::filesystem;

// K designs of three arrays: q (K, 101, 8, 2) doubles, supporting (K, 101, 8) bytes, design (K)
// int64; different chunk rows so their chunk boundaries differ.
struct Rows {
  std::size_t K;
  std::vector<double> q;
  std::vector<std::uint8_t> supporting;
  std::vector<std::int64_t> design;
  explicit Rows(std::size_t k) : K(k), q(k * 1616), supporting(k * 808), design(k) {
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = std::sin(1e-3 * double(i)) * (1 + double(i % 5) / 3.0);
    for (std::size_t i = 0; i < supporting.size(); ++i) supporting[i] = std::uint8_t((i / 37) % 2);
    for (std::size_t i = 0; i < K; ++i) design[i] = std::int64_t(3 * i + 1);
  }
};

std::vector<StackedArray> arrays(StackedType float_type = StackedType::F64) {
  return {{"q", 1616, float_type, 32}, {"supporting", 808, StackedType::U8, 32}, {"design", 1, StackedType::I64, 64}};
}

// Feeds rows [0, K) in runs of `runs` (sizes), encoding on two threads; chunks by (array, index).
using Chunks = std::map<std::pair<std::size_t, std::uint64_t>, EncodedChunk>;
void feed(StackedChunker& c, const Rows& r, std::uint64_t from, const std::vector<std::uint64_t>& runs, Chunks& out) {
  std::uint64_t at = from;
  for (std::uint64_t n : runs) {
    StackedRows rows{at, n, {r.q.data() + at * 1616, r.supporting.data() + at * 808, r.design.data() + at}};
    const std::size_t tasks = c.add(rows);
    std::thread other([&] {
      ChunkScratch s;
      for (std::size_t t = 1; t < tasks; t += 2) c.encode(t, s);
    });
    ChunkScratch s;
    for (std::size_t t = 0; t < tasks; t += 2) c.encode(t, s);
    other.join();
    auto runs_done = c.take();
    for (std::size_t a = 0; a < runs_done.size(); ++a)
      for (std::size_t k = 0; k < runs_done[a].chunks.size(); ++k)
        out[{a, runs_done[a].first_chunk + k}] = runs_done[a].chunks[k];
    at += n;
  }
}

class StackedChunksTest : public ::testing::Test {
 protected:
  void SetUp() override {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    path_ = (fs::temp_directory_path() / ("pw_stacked_" + std::to_string(::getpid()) + "_" +
                                          ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".h5"))
                .string();
  }
  void TearDown() override { fs::remove(path_); }
  std::string path_;
};

hid_t make(hid_t file, const StackedArray& a, hsize_t K, hid_t type, bool direct) {
  std::vector<hsize_t> dims{K}, chunk{a.chunk_rows};
  if (a.name == "q") dims = {K, 101, 8, 2}, chunk = {a.chunk_rows, 101, 8, 2};
  if (a.name == "supporting") dims = {K, 101, 8}, chunk = {a.chunk_rows, 101, 8};
  h5::Handle space{H5Screate_simple(int(dims.size()), dims.data(), nullptr), "space"};
  h5::Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), "dcpl"};
  H5Pset_chunk(dcpl, int(chunk.size()), chunk.data());
  set_chunk_pipeline(dcpl, a.codec(ChunkCodec{}));
  const std::string name = a.name + (direct ? "_direct" : "_hdf5");
  return H5Dcreate2(file, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
}

TEST_F(StackedChunksTest, RunsOfAnyLengthReadBackExactlyAndMatchHdf5) {
  const Rows r(203);
  StackedChunker c(arrays(), ChunkCodec{});
  Chunks chunks;
  feed(c, r, 0, {0, 5, 40, 1, 30, 24, 0, 64, 39}, chunks);  // 203 rows
  ASSERT_EQ(c.next_row(), 203u);
  const auto open = c.encode_open();  // the edge chunks: 203 = 6 x 32 + 11 = 3 x 64 + 11
  EXPECT_EQ(c.open_rows(0), 11u);
  EXPECT_EQ(c.open_rows(2), 11u);

  h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
  const hid_t types[3] = {H5T_IEEE_F64LE, H5T_STD_U8LE, H5T_STD_I64LE};
  const hid_t mem[3] = {H5T_NATIVE_DOUBLE, H5T_NATIVE_UINT8, H5T_NATIVE_INT64};
  const void* src[3] = {r.q.data(), r.supporting.data(), r.design.data()};
  for (std::size_t a = 0; a < 3; ++a) {
    const StackedArray& s = c.arrays()[a];
    h5::Handle direct{make(file, s, 203, types[a], true), "direct"};
    h5::Handle by_hdf5{make(file, s, 203, types[a], false), "by_hdf5"};
    ASSERT_TRUE(chunk_pipeline_matches(direct, s.codec(ChunkCodec{})));
    ASSERT_GE(H5Dwrite(by_hdf5, mem[a], H5S_ALL, H5S_ALL, H5P_DEFAULT, src[a]), 0);
    const std::uint64_t n_chunks = (203 + s.chunk_rows - 1) / s.chunk_rows;
    for (std::uint64_t j = 0; j < n_chunks; ++j) {
      const EncodedChunk& e = j < 203 / s.chunk_rows ? chunks.at({a, j}) : open[a];
      std::vector<hsize_t> offset(a == 0 ? 4 : a == 1 ? 3 : 1, 0);
      offset[0] = j * s.chunk_rows;
      write_encoded_chunk(direct, offset, e);
      EXPECT_EQ(e.bytes, read_encoded_chunk(by_hdf5, offset).bytes) << s.name << " chunk " << j;
    }
    const std::size_t bytes = 203 * s.row_values * s.memory_size();
    std::vector<std::uint8_t> back(bytes);
    ASSERT_GE(H5Dread(direct, mem[a], H5S_ALL, H5S_ALL, H5P_DEFAULT, back.data()), 0) << s.name;
    EXPECT_EQ(std::memcmp(back.data(), src[a], bytes), 0) << s.name;
  }
}

TEST_F(StackedChunksTest, ResumedFromSavedOpenChunksGivesTheSameChunks) {
  const Rows r(150);
  Chunks whole, resumed;
  StackedChunker a(arrays(), ChunkCodec{});
  feed(a, r, 0, {17, 50, 3, 80}, whole);
  const auto end_open = a.encode_open();

  StackedChunker b(arrays(), ChunkCodec{});
  feed(b, r, 0, {17, 50}, resumed);
  const std::uint64_t at = b.next_row();
  const auto saved = b.encode_open(saved_open_codec());  // what a chunk of a partial sweep keeps
  StackedChunker c(arrays(), ChunkCodec{});              // a new process
  c.restore(at, saved, saved_open_codec());
  feed(c, r, at, {3, 80}, resumed);
  EXPECT_EQ(whole.size(), resumed.size());
  for (const auto& [key, chunk] : whole) EXPECT_EQ(chunk.bytes, resumed.at(key).bytes);
  const auto end_open2 = c.encode_open();
  for (std::size_t i = 0; i < end_open.size(); ++i) EXPECT_EQ(end_open[i].bytes, end_open2[i].bytes);

  // a damaged saved open chunk is refused, not used
  auto bad = saved;
  bad[0].bytes[bad[0].bytes.size() / 3] ^= 1;
  StackedChunker d(arrays(), ChunkCodec{});
  EXPECT_THROW(d.restore(at, bad, saved_open_codec()), std::runtime_error);
}

TEST_F(StackedChunksTest, Float32StoresRoundedValues) {
  const Rows r(40);
  StackedChunker c(arrays(StackedType::F32), ChunkCodec{});
  Chunks chunks;
  feed(c, r, 0, {40}, chunks);
  const auto open = c.encode_open();  // rows 32..39 of q
  const StackedArray& q = c.arrays()[0];
  const auto raw0 = decode_chunk(q.codec(ChunkCodec{}), chunks.at({0, 0}), q.chunk_bytes());
  const auto raw1 = decode_chunk(q.codec(ChunkCodec{}), open[0], q.chunk_bytes());
  for (std::size_t i : {std::size_t(0), std::size_t(777), std::size_t(32 * 1616 - 1)}) {
    float f;
    std::memcpy(&f, raw0.data() + 4 * i, 4);
    EXPECT_EQ(f, static_cast<float>(r.q[i]));
  }
  float f;
  std::memcpy(&f, raw1.data() + 4 * 5, 4);
  EXPECT_EQ(f, static_cast<float>(r.q[32 * 1616 + 5]));
  std::memcpy(&f, raw1.data() + 4 * (8 * 1616), 4);  // padding past the 8 open rows
  EXPECT_EQ(f, 0.0f);
}

TEST_F(StackedChunksTest, EncodedStepsRoundTripThroughAChunkFileAndDamageIsRefused) {
  const Rows r(120);
  StackedChunker c(arrays(), ChunkCodec{});
  c.add(StackedRows{0, 45, {r.q.data(), r.supporting.data(), r.design.data()}});
  ChunkScratch scratch;
  for (std::size_t t = 0; t < 2; ++t) c.encode(t, scratch);  // q and supporting chunk 0
  c.take();
  const std::size_t tasks = c.add(StackedRows{45, 75, {r.q.data() + 45 * 1616, r.supporting.data() + 45 * 808, r.design.data() + 45}});
  for (std::size_t t = 0; t < tasks; ++t) c.encode(t, scratch);
  EncodedSteps e;
  e.first_row = 45;
  e.n_rows = 75;
  e.runs = c.take();
  e.open = c.encode_open(saved_open_codec());
  e.design.assign(r.design.begin() + 45, r.design.end());
  ASSERT_EQ(e.runs[0].first_chunk, 1u);
  ASSERT_EQ(e.runs[0].chunks.size(), 2u);  // q chunks 1, 2 (rows 32..95); 96..119 open
  ASSERT_EQ(e.runs[2].chunks.size(), 1u);  // design chunk 0 (rows 0..63)
  {
    h5::Handle file{H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
    write_encoded_steps(file, c.arrays(), e);
  }
  h5::Handle file{H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "file"};
  ASSERT_TRUE(has_encoded_steps(file));
  const EncodedSteps back = read_encoded_steps(file, c.arrays(), c.codec());
  EXPECT_EQ(back.first_row, 45u);
  EXPECT_EQ(back.n_rows, 75u);
  EXPECT_EQ(back.design, e.design);
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(back.runs[a].first_chunk, e.runs[a].first_chunk);
    ASSERT_EQ(back.runs[a].chunks.size(), e.runs[a].chunks.size());
    for (std::size_t k = 0; k < e.runs[a].chunks.size(); ++k) EXPECT_EQ(back.runs[a].chunks[k].bytes, e.runs[a].chunks[k].bytes);
    EXPECT_EQ(back.open[a].bytes, e.open[a].bytes);
  }
  // a chunk whose bytes were damaged before they were written, and rows that do not match
  auto arr = c.arrays();
  EncodedSteps bad = e;
  bad.runs[0].chunks[1].bytes[100] ^= 0x40;
  const std::string other = path_ + ".bad.h5";
  {
    h5::Handle f{H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "f"};
    write_encoded_steps(f, arr, bad);
  }
  {
    h5::Handle f{H5Fopen(other.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "f"};
    EXPECT_THROW(read_encoded_steps(f, arr, c.codec()), std::runtime_error);
  }
  arr[0].chunk_rows = 16;  // read as another layout
  EXPECT_THROW(read_encoded_steps(file, arr, c.codec()), std::runtime_error);
  // a rewritten filter mask (compression "skipped" on a compressed chunk): refused, not decoded as raw
  EncodedSteps masked = e;
  masked.runs[0].chunks[0].filter_mask = 1u << unsigned(c.codec().compression_bit());
  const std::string remasked = path_ + ".mask.h5";
  {
    h5::Handle f{H5Fcreate(remasked.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "f"};
    write_encoded_steps(f, c.arrays(), masked);
  }
  {
    h5::Handle f{H5Fopen(remasked.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "f"};
    try {
      read_encoded_steps(f, c.arrays(), c.codec());
      ADD_FAILURE() << "a rewritten mask was accepted";
    } catch (const std::runtime_error& ex) {
      EXPECT_NE(std::string(ex.what()).find("filter mask"), std::string::npos) << ex.what();
    }
  }
  fs::remove(remasked);
  fs::remove(other);
}

TEST(TrajectoryChunkRows, WholeDesignsWithinOneMebibyte) {
  EXPECT_EQ(trajectory_chunk_rows(101 * 8 * 3 * 8), 32u);  // reaction at the default 100 samples
  EXPECT_EQ(trajectory_chunk_rows(2 << 20), 1u);
  EXPECT_EQ(trajectory_chunk_rows(8), 1024u);
  for (std::size_t b : {std::size_t(100), std::size_t(19392), std::size_t(300000)})
    EXPECT_LE(trajectory_chunk_rows(b) * b, std::size_t(1) << 20);
}

}  // namespace
}  // namespace pw
