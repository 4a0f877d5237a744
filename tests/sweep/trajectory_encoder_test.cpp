// sweep/trajectory_encoder: stacked rows encoded on a TBB arena, in runs of rows. Every completed
// chunk, decoded with io's codec, holds exactly its R designs' values (built here from the rows
// by hand, little-endian stored type); the edge chunks the open rows then zeros. An encoder
// restored from the rows before a point (a resume computes them again) continues byte for byte
// as the uninterrupted one.
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include "sweep/trajectory_encoder.hpp"

namespace pw {
namespace {

constexpr std::uint64_t kRows = 11;

std::vector<StackedArray> arrays() {
  return {{"a", 3, StackedType::F64, 4}, {"b", 1, StackedType::I64, 3}, {"c", 2, StackedType::U8, 5}};
}

// The rows in memory type, design-major: a (11, 3) double, b (11) int64, c (11, 2) uint8.
struct Data {
  std::vector<double> a;
  std::vector<std::int64_t> b;
  std::vector<std::uint8_t> c;
  Data() {
    for (std::uint64_t r = 0; r < kRows; ++r) {
      for (int k = 0; k < 3; ++k) a.push_back(0.25 * double(r) - 1.5 * k + 1e-3);
      b.push_back(std::int64_t(r * r) - 40);
      for (int k = 0; k < 2; ++k) c.push_back(std::uint8_t(200 + 3 * r + k));
    }
  }
  StackedRows rows(std::uint64_t first, std::uint64_t count) const {
    return {first, count, {a.data() + first * 3, b.data() + first, c.data() + first * 2}};
  }
  // Raw bytes of chunk j of array n: its rows (those that exist), zeros after (x86: little-endian).
  std::vector<std::uint8_t> chunk(std::size_t n, std::uint64_t j) const {
    const StackedArray s = arrays()[n];
    std::vector<std::uint8_t> raw(s.chunk_bytes(), 0);
    const std::uint64_t begin = j * s.chunk_rows, end = std::min(kRows, begin + s.chunk_rows);
    const void* src = n == 0 ? static_cast<const void*>(a.data()) : n == 1 ? static_cast<const void*>(b.data()) : c.data();
    if (end > begin)
      std::memcpy(raw.data(), static_cast<const std::uint8_t*>(src) + begin * s.row_bytes(), (end - begin) * s.row_bytes());
    return raw;
  }
};

using Chunks = std::map<std::pair<std::size_t, std::uint64_t>, EncodedChunk>;  // (array, chunk)

void collect(const EncodedSteps& e, Chunks& out) {
  for (std::size_t n = 0; n < e.runs.size(); ++n)
    for (std::size_t k = 0; k < e.runs[n].chunks.size(); ++k) out[{n, e.runs[n].first_chunk + k}] = e.runs[n].chunks[k];
}

TEST(TrajectoryEncoder, ChunksDecodeToTheirRows) {
  tbb::task_arena arena(2);
  const Data data;
  TrajectoryEncoder enc(arrays(), ChunkCodec{}, arena);
  Chunks chunks;
  for (auto [first, count] : {std::pair<std::uint64_t, std::uint64_t>{0, 3}, {3, 4}, {7, 4}}) {
    const EncodedSteps e = enc.encode(data.rows(first, count));
    EXPECT_EQ(e.first_row, first);
    EXPECT_EQ(e.n_rows, count);
    collect(e, chunks);
  }
  EXPECT_EQ(enc.next_row(), kRows);
  // Completed: a rows 0..7 (2 chunks of 4), b 0..8 (3 of 3), c 0..9 (2 of 5): 7 in all.
  ASSERT_EQ(chunks.size(), 7u);
  const std::uint64_t completed[] = {2, 3, 2};
  for (std::size_t n = 0; n < 3; ++n) {
    const StackedArray s = arrays()[n];
    for (std::uint64_t j = 0; j < completed[n]; ++j) {
      ASSERT_EQ(chunks.count({n, j}), 1u) << s.name << " chunk " << j;
      EXPECT_EQ(decode_chunk(s.codec(enc.codec()), chunks.at({n, j}), s.chunk_bytes()), data.chunk(n, j)) << s.name << j;
    }
  }
  // The edge chunks: a's rows 8..10, b's 9..10, c's 10, zero-padded.
  const auto edges = enc.edge_chunks();
  ASSERT_EQ(edges.size(), 3u);
  for (std::size_t n = 0; n < 3; ++n) {
    const StackedArray s = arrays()[n];
    const auto raw = decode_chunk(s.codec(enc.codec()), edges[n], s.chunk_bytes());
    EXPECT_EQ(raw, data.chunk(n, completed[n])) << s.name;
  }
  double back = 0;  // and a value read from the bytes as a reader would: a[9][2] in chunk 2, row 1
  std::memcpy(&back, decode_chunk(arrays()[0].codec(enc.codec()), edges[0], 96).data() + (1 * 3 + 2) * 8, 8);
  EXPECT_EQ(back, 0.25 * 9 - 3.0 + 1e-3);
}

TEST(TrajectoryEncoder, RestoredContinuesAsUninterrupted) {
  tbb::task_arena arena(2);
  const Data data;
  ChunkCodec codec;
  codec.engine = DeflateEngine::Libdeflate;
  TrajectoryEncoder whole(arrays(), codec, arena);
  (void)whole.encode(data.rows(0, 6));
  Chunks rest_whole;
  collect(whole.encode(data.rows(6, 5)), rest_whole);

  // A new process after 6 rows: a holds rows 4, 5 open, b nothing (2 whole chunks), c row 5.
  TrajectoryEncoder resumed(arrays(), codec, arena);
  ASSERT_EQ(resumed.rows_open_at(6), 2u);
  resumed.restore_rows(6, data.rows(4, 2));
  EXPECT_EQ(resumed.next_row(), 6u);
  Chunks rest;
  collect(resumed.encode(data.rows(6, 5)), rest);
  ASSERT_EQ(rest.size(), rest_whole.size());
  for (const auto& [at, c] : rest_whole) {
    ASSERT_EQ(rest.count(at), 1u);
    EXPECT_EQ(rest.at(at).bytes, c.bytes) << "array " << at.first << " chunk " << at.second;
    EXPECT_EQ(rest.at(at).filter_mask, c.filter_mask);
  }
  const auto e1 = whole.edge_chunks(), e2 = resumed.edge_chunks();
  for (std::size_t n = 0; n < 3; ++n) EXPECT_EQ(e1[n].bytes, e2[n].bytes) << n;
  // And both are the rows: a's chunk 1 (rows 4..7) spans the interruption.
  EXPECT_EQ(decode_chunk(arrays()[0].codec(codec), rest.at({0, 1}), 96), data.chunk(0, 1));
  // Fewer rows than are open there: refused.
  TrajectoryEncoder short_of(arrays(), codec, arena);
  EXPECT_THROW(short_of.restore_rows(6, data.rows(5, 1)), std::logic_error);
}

}  // namespace
}  // namespace pw
