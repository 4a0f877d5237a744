#include "io/stacked_chunks.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace pw {

std::size_t StackedArray::stored_size() const {
  switch (type) {
    case StackedType::F64:
    case StackedType::I64: return 8;
    case StackedType::F32: return 4;
    case StackedType::U8: return 1;
  }
  return 8;
}

std::size_t StackedArray::memory_size() const { return type == StackedType::U8 ? 1 : 8; }

ChunkCodec StackedArray::codec(const ChunkCodec& base) const {
  ChunkCodec c = base;
  c.element_size = stored_size();
  return c;
}

std::uint64_t trajectory_chunk_rows(std::size_t largest_row_bytes) {
  std::uint64_t r = 1;
  while (r < 1024 && 2 * r * std::max<std::size_t>(largest_row_bytes, 1) <= (std::size_t(1) << 20)) r *= 2;
  return r;
}

StackedChunker::StackedChunker(std::vector<StackedArray> arrays, const ChunkCodec& codec)
    : arrays_(std::move(arrays)), codec_(codec) {
  for (const auto& a : arrays_) {
    if (a.chunk_rows == 0 || a.row_values == 0) throw std::invalid_argument("stacked array " + a.name + ": empty chunk");
    open_.emplace_back(a.chunk_bytes());  // unset (LargeBuffer): rows are written before they are read
  }
}

void StackedChunker::to_stored(std::size_t a, const void* src, std::uint64_t rows, std::uint8_t* dst) const {
  const StackedArray& s = arrays_[a];
  const std::size_t n = std::size_t(rows) * s.row_values;
  if (s.type == StackedType::F32) {
    const double* d = static_cast<const double*>(src);
    for (std::size_t i = 0; i < n; ++i) {
      const float f = static_cast<float>(d[i]);  // round to nearest
      std::memcpy(dst + 4 * i, &f, 4);
    }
  } else {
    std::memcpy(dst, src, n * s.stored_size());  // little-endian host: memory bytes = file bytes
  }
}

std::size_t StackedChunker::add(const StackedRows& rows) {
  if (rows.first != next_) throw std::logic_error("stacked rows out of order");
  if (rows.data.size() != arrays_.size()) throw std::logic_error("stacked rows: one pointer per array expected");
  pending_ = rows;
  tasks_.clear();
  done_.assign(arrays_.size(), {});
  const std::uint64_t end = rows.first + rows.count;
  for (std::size_t a = 0; a < arrays_.size(); ++a) {
    const std::uint64_t R = arrays_[a].chunk_rows, j0 = rows.first / R, j1 = end / R;  // chunks [j0, j1) complete
    done_[a].first_chunk = j0;
    done_[a].chunks.resize(std::size_t(j1 - j0));
    for (std::uint64_t j = j0; j < j1; ++j) tasks_.push_back({a, j});
  }
  // the largest chunks first (their array's chunk bytes: the cost of encoding one), so that the
  // last tasks the threads share out are the small ones and none waits long for the others
  std::stable_sort(tasks_.begin(), tasks_.end(), [&](const Task& x, const Task& y) {
    return arrays_[x.array].chunk_bytes() > arrays_[y.array].chunk_bytes();
  });
  return tasks_.size();
}

std::span<const std::uint8_t> StackedChunker::chunk_bytes(std::size_t a, std::uint64_t j, ChunkScratch& scratch) const {
  const StackedArray& s = arrays_[a];
  const std::uint64_t R = s.chunk_rows, lo = j * R, p0 = pending_.first;
  const auto* src = static_cast<const std::uint8_t*>(pending_.data[a]);
  if (lo >= p0) {  // wholly in the pending rows
    const std::uint8_t* first = src + std::size_t(lo - p0) * s.row_values * s.memory_size();
    if (s.type != StackedType::F32) return {first, s.chunk_bytes()};
    scratch.gather.resize(s.chunk_bytes());
    to_stored(a, first, R, scratch.gather.data());
    return scratch.gather;
  }
  // the open chunk: its rows [lo, p0) so far, then pending rows up to (j + 1) R
  scratch.gather.resize(s.chunk_bytes());
  std::memcpy(scratch.gather.data(), open_[a].data(), std::size_t(p0 - lo) * s.row_bytes());
  to_stored(a, src, lo + R - p0, scratch.gather.data() + std::size_t(p0 - lo) * s.row_bytes());
  return scratch.gather;
}

void StackedChunker::encode(std::size_t task, ChunkScratch& scratch) {
  const Task& t = tasks_.at(task);
  const std::span<const std::uint8_t> raw = chunk_bytes(t.array, t.chunk, scratch);
  EncodedChunk& out = done_[t.array].chunks[std::size_t(t.chunk - done_[t.array].first_chunk)];
  encode_chunk(arrays_[t.array].codec(codec_), raw, out, scratch);
}

std::vector<EncodedChunkRun> StackedChunker::take() {
  const std::uint64_t p0 = pending_.first, p1 = p0 + pending_.count;
  for (std::size_t a = 0; a < arrays_.size(); ++a) {
    const StackedArray& s = arrays_[a];
    const std::uint64_t R = s.chunk_rows;
    const auto* src = static_cast<const std::uint8_t*>(pending_.data[a]);
    LargeBuffer<std::uint8_t>& open = open_[a];
    if (p1 / R == p0 / R) {  // still the same open chunk: append
      to_stored(a, src, p1 - p0, open.data() + std::size_t(p0 % R) * s.row_bytes());
    } else {  // a new open chunk: the rows past the last completed chunk
      const std::uint64_t lo = (p1 / R) * R;
      to_stored(a, src + std::size_t(lo - p0) * s.row_values * s.memory_size(), p1 - lo, open.data());
    }
  }
  next_ = p1;
  pending_ = {};
  pending_.first = next_;
  tasks_.clear();
  return std::move(done_);
}


std::vector<EncodedChunk> StackedChunker::encode_open(const ChunkCodec& codec) const {
  std::vector<EncodedChunk> out(arrays_.size());
  ChunkScratch scratch;
  for (std::size_t a = 0; a < arrays_.size(); ++a) encode_open(a, codec, out[a], scratch);
  return out;
}

void StackedChunker::encode_open(std::size_t a, const ChunkCodec& codec, EncodedChunk& out, ChunkScratch& scratch) const {
  out = {};
  const std::size_t used = std::size_t(open_rows(a)) * arrays_[a].row_bytes();
  if (used == 0) return;
  // the open rows, then zeros to the chunk's end (the edge chunk's elements past the extent)
  scratch.gather.resize(arrays_[a].chunk_bytes());
  std::memcpy(scratch.gather.data(), open_[a].data(), used);
  std::memset(scratch.gather.data() + used, 0, scratch.gather.size() - used);
  encode_chunk(arrays_[a].codec(codec), scratch.gather, out, scratch);
}

std::uint64_t StackedChunker::rows_open_at(std::uint64_t next_row) const {
  std::uint64_t k = 0;
  for (const auto& a : arrays_) k = std::max<std::uint64_t>(k, next_row % a.chunk_rows);
  return k;
}

void StackedChunker::restore_rows(std::uint64_t next_row, const StackedRows& before) {
  if (before.data.size() != arrays_.size()) throw std::logic_error("rows before: one pointer per array expected");
  if (before.first + before.count != next_row) throw std::logic_error("rows before do not end at the row restored");
  if (before.count < rows_open_at(next_row)) throw std::logic_error("fewer rows before than the open chunks hold");
  next_ = next_row;
  pending_ = {};
  pending_.first = next_;
  for (std::size_t a = 0; a < arrays_.size(); ++a) {
    const std::uint64_t used = open_rows(a);  // the last `used` rows of `before`
    if (used == 0) continue;
    const auto* src = static_cast<const std::uint8_t*>(before.data[a]) +
                      std::size_t(before.count - used) * arrays_[a].row_values * arrays_[a].memory_size();
    to_stored(a, src, used, open_[a].data());
  }
}

}  // namespace pw
