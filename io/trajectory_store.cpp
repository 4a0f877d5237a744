// pipewalker/io/trajectory_store.cpp — the layout of a sweep file's /trajectories: the final
// file's stacked arrays and codec, the rows handed to the encoder, and reading steps back.
#include "io/sweep_meta.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <type_traits>

#include "core/parameters.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file_parts.hpp"

namespace pw {

std::vector<StackedArray> final_trajectory_arrays(const SweepMeta& m) {
  return trajectory_arrays(m.n_samples, parameter_count(), m.axes.size(), m.precision == TrajectoryPrecision::Float32);
}

ChunkCodec final_trajectory_codec(const SweepMeta& m) {
  ChunkCodec c;  // shuffle, ..., Fletcher32
  if (m.compression == TrajectoryCompression::Lz4) {
    c.compression = ChunkCompression::Lz4;
  } else {  // gzip: deflate level 1, by libdeflate (twice zlib's speed, the same format)
    c.compression = ChunkCompression::Deflate;
    c.level = 1;
    c.engine = DeflateEngine::Libdeflate;
  }
  return c;
}

StackedRows trajectory_rows(const StackedSteps& s, std::uint64_t first_row, const SweepMeta& meta,
                            std::vector<std::int64_t>& gi) {
  const std::size_t k = s.count(), d = meta.axes.size();
  gi.assign(k * d, 0);
  for (std::size_t r = 0; r < k; ++r) {
    std::uint64_t l = s.design[r];
    for (std::size_t j = d; j-- > 0;) {
      const std::uint64_t n = meta.axes[j].size();
      gi[r * d + j] = std::int64_t(l % n);
      l /= n;
    }
  }
  StackedRows rows;
  rows.first = first_row;
  rows.count = k;
  rows.data = {s.speed.data()};
#define PW_X(name, ...) rows.data.push_back(s.name.data());
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  rows.data.push_back(s.design_values.data());
  rows.data.push_back(s.derived_values.data());
  rows.data.push_back(gi.data());
  return rows;
}

EncodeRunner serial_encode_runner() {
  return [](std::size_t tasks, const std::function<void(std::size_t, ChunkScratch&)>& task) {
    ChunkScratch scratch;
    for (std::size_t t = 0; t < tasks; ++t) task(t, scratch);
  };
}

namespace sweep_io {

// ---- /trajectories, from PW_STEP_ARRAYS ---------------------------------------------------------

// A dataset whose chunks are written encoded (direct chunk write): chunked over `chunk_rows`
// whole designs, with `codec`'s pipeline (checked), of file type `type`.
Handle create_direct_dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                             std::uint64_t chunk_rows, const ChunkCodec& codec) {
  std::vector<hsize_t> chunk = dims, maxdims = dims;
  chunk[0] = chunk_rows;
  // chunks of R designs whatever the count (R does not depend on it, so that the workers can
  // encode before the count is known): HDF5 allows chunks longer than a dimension only if that
  // dimension is extendible
  maxdims[0] = H5S_UNLIMITED;
  Handle space(H5Screate_simple(int(dims.size()), dims.data(), maxdims.data()), "create the dataspace of " + name);
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE), "create a property list");
  h5::check(H5Pset_chunk(dcpl, int(chunk.size()), chunk.data()), "set the chunks of " + name);
  set_chunk_pipeline(dcpl, codec);
  h5::check(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "set the fill time of " + name);
  Handle d(H5Dcreate2(loc, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "create dataset " + name);
  if (!chunk_pipeline_matches(d, codec)) throw std::logic_error(name + ": filter pipeline differs from the chunk codec's");
  return d;
}

// A partial file's step arrays (PW_STEP_ARRAYS order) as stacked arrays: one design per chunk,
// in the stored types (float64, uint8 for supporting).
std::vector<StackedArray> partial_step_arrays(int n_samples) {
  std::vector<StackedArray> v;
#define PW_X(name, type, dims, units, long_name)                                                  \
  {                                                                                              \
    std::size_t n = 1;                                                                           \
    for (auto d : step_array_shape(StepArrayInfo{#name, #type, dims, units, long_name}, n_samples)) \
      n *= std::size_t(d);                                                                       \
    v.push_back({#name, n, std::is_same_v<type, double> ? StackedType::F64 : StackedType::U8, 1}); \
  }
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  return v;
}

// Reads steps [i0, i0 + k) of a /trajectories group (without `step_arrays`: all but the step
// arrays).
void read_steps_rows(hid_t g, hsize_t i0, hsize_t k, int n_samples, StackedSteps& out, bool step_arrays) {
  if (k == 0) return;
  if (out.count() == 0) out.n_samples = n_samples;
  std::vector<std::int64_t> design(k);
  h5::read_box<std::int64_t>(Handle(h5::open_dataset(g, "design")), {i0}, {k}, design.data());
  for (auto d : design) {
    if (d < 0) throw std::runtime_error("negative trajectory design index");
    out.design.push_back(std::uint64_t(d));
  }
  auto grow = [&](auto& vec, const char* name) {
    Handle ds = h5::open_dataset(g, name);
    std::vector<hsize_t> shape = h5::shape(ds), start(shape.size(), 0);
    if (shape.empty() || shape[0] < i0 + k) throw std::runtime_error(std::string("trajectory array ") + name + " is too short");
    start[0] = i0;
    shape[0] = k;
    hsize_t n = 1;
    for (auto c : shape) n *= c;
    const std::size_t old = vec.size();
    vec.resize(old + n);
    h5::read_box(hid_t(ds), start, shape, vec.data() + old);
  };
  grow(out.speed, "speed");
#define PW_X(name, ...) \
  if (step_arrays) grow(out.name, #name);
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  grow(out.design_values, "design_values");
  grow(out.derived_values, "derived_values");
}

// The `design` index of a /trajectories group (empty without the group).
std::vector<std::int64_t> read_step_index(hid_t file) {
  if (!h5::exists(file, "trajectories")) return {};
  Handle g = h5::open_group(file, "trajectories");
  return h5::read_all<std::int64_t>(g, "design");
}

}  // namespace sweep_io
}  // namespace pw
