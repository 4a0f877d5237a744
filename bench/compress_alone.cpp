// compress_alone: what compressing a sweep's trajectories alone takes on T threads, the measure of
// issue 22's item 18 (end to end at least 0.8x what compression alone allows on the same cores).
//
//   build/bin/compress_alone FILE.h5 [THREADS] [REPEATS]
//
// Reads every chunked, filtered dataset of FILE's /trajectories into memory, cut into its HDF5
// chunks (the last zero-padded, as the sweep encodes it), then encodes all of them through the
// dataset's own pipeline (io/hdf5_chunk_codec: shuffle, deflate by libdeflate or LZ4, Fletcher32)
// on THREADS threads (default 2), REPEATS times (default 3). Prints the best wall time and its
// CPU time, and the raw and encoded bytes; nothing is written.
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/hdf5_chunk_codec.hpp"

namespace {

struct Chunks {
  pw::ChunkCodec codec;
  std::size_t chunk_bytes = 0;
  std::vector<std::uint8_t> raw;  // n chunks of chunk_bytes, back to back
  std::size_t count() const { return raw.size() / chunk_bytes; }
};

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The dataset's pipeline as a ChunkCodec, or false if it is not one the sweep writes.
bool codec_of(hid_t ds, pw::ChunkCodec& c) {
  const hid_t dcpl = H5Dget_create_plist(ds);
  if (H5Pget_layout(dcpl) != H5D_CHUNKED) {
    H5Pclose(dcpl);
    return false;
  }
  c = {};
  c.shuffle = false;
  c.compression = pw::ChunkCompression::None;
  c.fletcher32 = false;
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0, cd[8] = {};
    std::size_t ncd = 8;
    const H5Z_filter_t f = H5Pget_filter2(dcpl, unsigned(i), &flags, &ncd, cd, 0, nullptr, nullptr);
    if (f == H5Z_FILTER_SHUFFLE) c.shuffle = true;
    if (f == H5Z_FILTER_FLETCHER32) c.fletcher32 = true;
    if (f == H5Z_FILTER_DEFLATE) {
      c.compression = pw::ChunkCompression::Deflate;
      c.level = int(cd[0]);
      c.engine = pw::DeflateEngine::Libdeflate;  // the sweep's engine
    }
    if (f == pw::kLz4FilterId) c.compression = pw::ChunkCompression::Lz4;
  }
  H5Pclose(dcpl);
  const hid_t t = H5Dget_type(ds);
  c.element_size = H5Tget_size(t);
  H5Tclose(t);
  return c.compression != pw::ChunkCompression::None;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE.h5 [THREADS] [REPEATS]\n", argv[0]);
    return 2;
  }
  const int threads = argc > 2 ? std::atoi(argv[2]) : 2, repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const hid_t f = H5Fopen(argv[1], H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    std::fprintf(stderr, "%s: cannot open %s\n", argv[0], argv[1]);
    return 1;
  }
  const hid_t g = H5Gopen2(f, "trajectories", H5P_DEFAULT);
  if (g < 0) {
    std::fprintf(stderr, "%s: %s has no /trajectories\n", argv[0], argv[1]);
    return 1;
  }
  std::vector<Chunks> all;
  hsize_t n_links = 0;
  H5Gget_num_objs(g, &n_links);
  for (hsize_t k = 0; k < n_links; ++k) {
    char name[256];
    H5Gget_objname_by_idx(g, k, name, sizeof name);
    if (H5Gget_objtype_by_idx(g, k) != H5G_DATASET) continue;
    const hid_t ds = H5Dopen2(g, name, H5P_DEFAULT);
    Chunks c;
    if (!codec_of(ds, c.codec)) {
      H5Dclose(ds);
      continue;
    }
    const hid_t space = H5Dget_space(ds), dcpl = H5Dget_create_plist(ds), type = H5Dget_type(ds);
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), chunk(static_cast<std::size_t>(rank));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Pget_chunk(dcpl, rank, chunk.data());
    std::size_t row = c.codec.element_size;
    for (int d = 1; d < rank; ++d) row *= std::size_t(dims[std::size_t(d)]);
    c.chunk_bytes = row * std::size_t(chunk[0]);
    const std::size_t n_chunks = std::size_t((dims[0] + chunk[0] - 1) / chunk[0]);
    c.raw.assign(n_chunks * c.chunk_bytes, 0);  // the edge chunk zero-padded
    if (dims[0] > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.raw.data()) < 0) {
      std::fprintf(stderr, "%s: cannot read trajectories/%s\n", argv[0], name);
      return 1;
    }
    H5Tclose(type);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Dclose(ds);
    if (n_chunks > 0) all.push_back(std::move(c));
  }
  H5Gclose(g);
  H5Fclose(f);
  struct Task {
    const Chunks* c;
    std::size_t k;
  };
  std::vector<Task> tasks;
  std::size_t raw_bytes = 0;
  for (const Chunks& c : all) {
    for (std::size_t k = 0; k < c.count(); ++k) tasks.push_back({&c, k});
    raw_bytes += c.raw.size();
  }
  tbb::task_arena arena(threads);
  tbb::enumerable_thread_specific<pw::ChunkScratch> scratch;
  std::vector<pw::EncodedChunk> out(tasks.size());
  double best_wall = 1e300, best_cpu = 0.0;
  for (int r = 0; r < std::max(repeats, 1); ++r) {
    const auto w0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    arena.execute([&] {
      tbb::parallel_for(std::size_t(0), tasks.size(), [&](std::size_t t) {
        const Task& x = tasks[t];
        pw::encode_chunk(x.c->codec, {x.c->raw.data() + x.k * x.c->chunk_bytes, x.c->chunk_bytes}, out[t], scratch.local());
      });
    });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    if (wall < best_wall) {
      best_wall = wall;
      best_cpu = cpu_seconds() - c0;
    }
  }
  std::size_t encoded = 0;
  for (const auto& e : out) encoded += e.bytes.size();
  std::printf("compression alone: %.3f s wall on %d threads (%.3f s of CPU), %zu chunks, %.1f MB raw -> %.1f MB\n",
              best_wall, threads, best_cpu, tasks.size(), double(raw_bytes) / 1e6, double(encoded) / 1e6);
  return 0;
}
