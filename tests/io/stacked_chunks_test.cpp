// io/stacked_chunks: rows arriving in runs of any length are cut into chunks of whole designs;
// stored by direct chunk write they read back (H5Dread, checksums verified) equal to the rows,
// byte for byte what HDF5's own pipeline stores, and an interrupted sequence continued from the
// rows before it gives the same chunks as an uninterrupted one. Encoded steps round-trip through
// a chunk file that refers to their chunks in a part file, and every fault of that file is refused.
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
  explicit Rows(std::size_t k, double scale = 1.0) : K(k), q(k * 1616), supporting(k * 808), design(k) {
    for (std::size_t i = 0; i < q.size(); ++i) q[i] = scale * std::sin(1e-3 * double(i)) * (1 + double(i % 5) / 3.0);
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

TEST_F(StackedChunksTest, ResumedFromTheRowsBeforeGivesTheSameChunks) {
  const Rows r(150);
  Chunks whole, resumed;
  StackedChunker a(arrays(), ChunkCodec{});
  feed(a, r, 0, {17, 50, 3, 80}, whole);
  const auto end_open = a.encode_open();

  StackedChunker b(arrays(), ChunkCodec{});
  feed(b, r, 0, {17, 50}, resumed);
  const std::uint64_t at = b.next_row();  // 67: q and supporting hold 3 rows open, design 3 (of 64)
  StackedChunker c(arrays(), ChunkCodec{});  // a new process, from the rows before (computed again)
  const std::uint64_t k = c.rows_open_at(at);
  ASSERT_EQ(k, 3u);
  c.restore_rows(at, StackedRows{at - k, k, {r.q.data() + (at - k) * 1616, r.supporting.data() + (at - k) * 808, r.design.data() + (at - k)}});
  EXPECT_EQ(c.next_row(), at);
  feed(c, r, at, {3, 80}, resumed);
  EXPECT_EQ(whole.size(), resumed.size());
  for (const auto& [key, chunk] : whole) EXPECT_EQ(chunk.bytes, resumed.at(key).bytes);
  const auto end_open2 = c.encode_open();
  for (std::size_t i = 0; i < end_open.size(); ++i) EXPECT_EQ(end_open[i].bytes, end_open2[i].bytes);

  // more rows before than open is fine (only the last ones are taken); fewer, or rows that do not
  // end at the row restored, are refused
  StackedChunker d(arrays(), ChunkCodec{});
  d.restore_rows(at, StackedRows{at - 10, 10, {r.q.data() + (at - 10) * 1616, r.supporting.data() + (at - 10) * 808, r.design.data() + (at - 10)}});
  Chunks again;
  feed(d, r, at, {3, 80}, again);
  for (const auto& [key, chunk] : whole)
    if (key.second >= 2) {
      EXPECT_EQ(chunk.bytes, again.at(key).bytes);
    }
  StackedChunker e(arrays(), ChunkCodec{});
  EXPECT_THROW(e.restore_rows(at, StackedRows{at - 2, 2, {r.q.data(), r.supporting.data(), r.design.data()}}), std::logic_error);
  EXPECT_THROW(e.restore_rows(at, StackedRows{at - 4, 3, {r.q.data(), r.supporting.data(), r.design.data()}}), std::logic_error);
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

// The completed chunks of `e` into a part file `dir/name` as the output would hold them (after
// `gap` bytes of other data, with 100 bytes between chunks); `e` then refers to them there.
void write_part_file(const fs::path& dir, const std::string& name, EncodedSteps& e, std::size_t gap = 1000) {
  std::string bytes(gap, '\x17');
  e.part_file = name;
  e.addresses.assign(e.runs.size(), {});
  for (std::size_t a = 0; a < e.runs.size(); ++a)
    for (const EncodedChunk& c : e.runs[a].chunks) {
      e.addresses[a].push_back(bytes.size());
      bytes.append(reinterpret_cast<const char*>(c.bytes.data()), c.bytes.size());
      bytes.append(100, '\x42');
    }
  std::FILE* f = std::fopen((dir / name).c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

void write_chunk_file(const std::string& path, const std::vector<StackedArray>& arrays, const EncodedSteps& e) {
  h5::Handle f{H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "file"};
  write_encoded_steps(f, arrays, e);
}

// The reason read_encoded_steps refuses the chunk file at `path` ("" if it reads it).
std::string refusal(const std::string& path, const std::vector<StackedArray>& arrays, const ChunkCodec& codec,
                    const fs::path& dir) {
  h5::Handle f{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "file"};
  try {
    read_encoded_steps(f, arrays, codec, dir.string());
    return "";
  } catch (const std::runtime_error& ex) {
    return ex.what();
  }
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
  e.design.assign(r.design.begin() + 45, r.design.end());
  ASSERT_EQ(e.runs[0].first_chunk, 1u);
  ASSERT_EQ(e.runs[0].chunks.size(), 2u);  // q chunks 1, 2 (rows 32..95); 96..119 open
  ASSERT_EQ(e.runs[2].chunks.size(), 1u);  // design chunk 0 (rows 0..63)
  const fs::path dir = path_ + ".d";
  fs::create_directories(dir);
  write_part_file(dir, "part-00000001.h5", e);
  write_chunk_file(path_, c.arrays(), e);
  {
    h5::Handle file{H5Fopen(path_.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "file"};
    ASSERT_TRUE(has_encoded_steps(file));
    EXPECT_EQ(read_encoded_part_file(file), "part-00000001.h5");
    const EncodedSteps back = read_encoded_steps(file, c.arrays(), c.codec(), dir.string());
    EXPECT_EQ(back.first_row, 45u);
    EXPECT_EQ(back.n_rows, 75u);
    EXPECT_EQ(back.design, e.design);
    EXPECT_EQ(back.part_file, e.part_file);
    EXPECT_EQ(back.addresses, e.addresses);
    for (std::size_t a = 0; a < 3; ++a) {
      EXPECT_EQ(back.runs[a].first_chunk, e.runs[a].first_chunk);
      ASSERT_EQ(back.runs[a].chunks.size(), e.runs[a].chunks.size());
      for (std::size_t k = 0; k < e.runs[a].chunks.size(); ++k) EXPECT_EQ(back.runs[a].chunks[k].bytes, e.runs[a].chunks[k].bytes);
    }
  }
  const auto arr = c.arrays();
  const fs::path part = dir / "part-00000001.h5";
  // the part file missing, a link to it, cut short: each refused, naming it
  fs::rename(part, dir / "kept");
  EXPECT_NE(refusal(path_, arr, c.codec(), dir).find("part-00000001.h5', which cannot be read"), std::string::npos)
      << refusal(path_, arr, c.codec(), dir);
  fs::create_symlink("kept", part);
  EXPECT_NE(refusal(path_, arr, c.codec(), dir).find("cannot be read"), std::string::npos) << refusal(path_, arr, c.codec(), dir);
  fs::remove(part);
  fs::copy_file(dir / "kept", part);
  fs::resize_file(part, e.addresses[0][1] + 10);
  EXPECT_NE(refusal(path_, arr, c.codec(), dir).find("past its end"), std::string::npos) << refusal(path_, arr, c.codec(), dir);
  // one byte of a chunk changed in the part file
  fs::remove(part);
  fs::copy_file(dir / "kept", part);
  {
    std::FILE* f = std::fopen(part.c_str(), "r+b");
    std::fseek(f, long(e.addresses[0][1] + 100), SEEK_SET);
    const int ch = std::fgetc(f);
    std::fseek(f, long(e.addresses[0][1] + 100), SEEK_SET);
    std::fputc(ch ^ 0x40, f);
    std::fclose(f);
  }
  EXPECT_NE(refusal(path_, arr, c.codec(), dir).find("chunk 2 at byte"), std::string::npos) << refusal(path_, arr, c.codec(), dir);
  // a chunk at its place that is whole (its own Fletcher32 right) but not the one recorded: the
  // recorded Fletcher32 rewritten (through HDF5, so that the chunk file itself stays whole)
  {
    const std::string copy = path_ + ".sum.h5";
    fs::copy_file(path_, copy);
    {
      h5::Handle f{H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), "file"};
      // the table encoded_steps/chunks: array, chunk, address, size, mask, Fletcher32; its first
      // row is q's (array 0) first completed chunk
      h5::Handle ds{H5Dopen2(f, "encoded_steps/chunks", H5P_DEFAULT), "chunks"};
      std::vector<std::uint64_t> table(std::size_t(H5Sget_simple_extent_npoints(h5::Handle{H5Dget_space(ds), "space"})));
      ASSERT_GE(table.size(), 6u);
      ASSERT_GE(H5Dread(ds, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, table.data()), 0);
      ASSERT_EQ(table[0], 0u);
      table[5] ^= 1u;
      ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, table.data()), 0);
    }
    EXPECT_NE(refusal(copy, arr, c.codec(), dir).find("chunk 1 at byte"), std::string::npos) << refusal(copy, arr, c.codec(), dir);
    fs::remove(copy);
  }
  // another run's part file of that name: other chunks (valid, each with its own Fletcher32)
  {
    const Rows other(120, 7.0);
    StackedChunker d(arrays(), ChunkCodec{});
    const std::size_t n = d.add(StackedRows{0, 120, {other.q.data(), other.supporting.data(), other.design.data()}});
    for (std::size_t t = 0; t < n; ++t) d.encode(t, scratch);
    EncodedSteps o = e;
    const auto runs = d.take();
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t k = 0; k < o.runs[a].chunks.size(); ++k) o.runs[a].chunks[k] = runs[a].chunks[o.runs[a].first_chunk + k];
    write_part_file(dir, "part-00000001.h5", o, 2000);
  }
  EXPECT_NE(refusal(path_, arr, c.codec(), dir).find("not the chunk this file recorded"), std::string::npos)
      << refusal(path_, arr, c.codec(), dir);
  fs::remove(part);
  fs::rename(dir / "kept", part);
  EXPECT_EQ(refusal(path_, arr, c.codec(), dir), "");
  // a chunk whose bytes were damaged before they were written, and rows that do not match
  EncodedSteps bad = e;
  bad.runs[0].chunks[1].bytes[100] ^= 0x40;
  const std::string other = path_ + ".bad.h5";
  write_part_file(dir, "part-00000002.h5", bad);
  write_chunk_file(other, arr, bad);
  EXPECT_NE(refusal(other, arr, c.codec(), dir), "");
  auto relaid = arr;
  relaid[0].chunk_rows = 16;  // read as another layout
  EXPECT_NE(refusal(path_, relaid, c.codec(), dir).find("do not match rows"), std::string::npos);
  // a rewritten filter mask (compression "skipped" on a compressed chunk): refused, not decoded as raw
  EncodedSteps masked = e;
  masked.runs[0].chunks[0].filter_mask = 1u << unsigned(c.codec().compression_bit());
  const std::string remasked = path_ + ".mask.h5";
  write_chunk_file(remasked, c.arrays(), masked);
  EXPECT_NE(refusal(remasked, arr, c.codec(), dir).find("filter mask"), std::string::npos) << refusal(remasked, arr, c.codec(), dir);
  // references without a part file's name are never written
  EncodedSteps unnamed = e;
  unnamed.part_file = "../elsewhere.h5";
  EXPECT_THROW(write_chunk_file(path_ + ".unnamed.h5", arr, unnamed), std::logic_error);
  fs::remove(path_ + ".unnamed.h5");
  fs::remove(remasked);
  fs::remove(other);
  fs::remove_all(dir);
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
