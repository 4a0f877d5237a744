// pipewalker/io/sweep_file.cpp — final and partial sweep files on the C layer (io/hdf5.hpp).
#include "io/sweep_file.hpp"
#include "io/file_attributes.hpp"

#include "io/output_safety.hpp"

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

namespace pw {

DamagedFile::DamagedFile(const std::string& path, const std::string& why)
    : InputError("'" + path + "' is damaged: " + why), path_(path) {}

std::string fingerprint_hex(std::uint64_t f) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f));
  return buf;
}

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
      const std::uint64_t n = meta.axes[j].values.size();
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

std::string SweepPart::text() const {
  return whole() ? std::string("whole") : std::to_string(shard_index) + "/" + std::to_string(shard_count);
}

std::optional<SweepPart> SweepPart::parse(const std::string& t) {
  if (t == "whole") return SweepPart{};
  const auto slash = t.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= t.size()) return std::nullopt;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (i != slash && (t[i] < '0' || t[i] > '9')) return std::nullopt;
  if (t.size() > 14) return std::nullopt;
  SweepPart p{std::stoi(t.substr(0, slash)), std::stoi(t.substr(slash + 1))};
  if (p.shard_count < 1 || p.shard_index < 1 || p.shard_index > p.shard_count) return std::nullopt;
  return p;
}

namespace {

using h5::Handle;

std::string join_lines(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "\n" : "") + v[i];
  return s;
}

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  if (s.empty()) return out;
  std::size_t p = 0;
  while (p <= s.size()) {
    auto q = s.find('\n', p);
    if (q == std::string::npos) q = s.size();
    out.push_back(s.substr(p, q - p));
    p = q + 1;
  }
  return out;
}

}  // namespace

bool is_index_coordinate(std::string_view key) { return key == "design" || key == "zip"; }

namespace {

std::vector<std::string> axis_keys(const SweepMeta& m) {
  std::vector<std::string> keys;
  for (const auto& a : m.axes) keys.push_back(a.key);
  return keys;
}

std::vector<hsize_t> grid_shape(const SweepMeta& m) {
  std::vector<hsize_t> s;
  for (const auto& a : m.axes) s.push_back(a.values.size());
  return s;
}

// Root attributes every sweep file shares.
void meta_attributes(hid_t root, const SweepMeta& m, const SweepPart& part) {
  h5::set_attr(root, "axes", join_lines(axis_keys(m)));
  h5::set_attr<std::uint64_t>(root, "n_designs", m.n_designs);
  h5::set_attr<std::uint64_t>(root, "chunk_size", m.chunk_size);
  h5::set_attr<std::uint64_t>(root, "n_chunks", m.n_chunks);
  h5::set_attr(root, "mode", m.mode);
  h5::set_attr(root, "trajectories", m.trajectories);
  h5::set_attr<std::int32_t>(root, "best", m.best);
  h5::set_attr<std::int32_t>(root, "n_samples", m.n_samples);
  h5::set_attr<double>(root, "v_max", m.v_max);
  h5::set_attr(root, "shard", part.text());
  for (const auto& [name, value] : m.attributes) h5::set_attr(root, name.c_str(), value);
}

void timing_attributes(hid_t root, const SweepTiming& t) {
  h5::set_attr<std::int32_t>(root, "threads", t.threads);
  h5::set_attr<double>(root, "run_seconds", t.run_seconds);
  h5::set_attr<double>(root, "compute_seconds", t.compute_seconds);
  h5::set_attr<double>(root, "write_seconds", t.write_seconds);
  h5::set_attr<double>(root, "designs_per_second", t.designs_per_second);
}

// Reads meta attributes; throws std::runtime_error("...") naming what is missing.
SweepMeta read_meta(hid_t f, SweepPart& part) {
  auto need_s = [&](const char* name) {
    auto v = h5::get_attr_string(f, name);
    if (!v) throw std::runtime_error(std::string("root attribute '") + name + "' is missing");
    return *v;
  };
  auto need_u = [&](const char* name) {
    auto v = h5::get_attr<std::uint64_t>(f, name);
    if (!v) throw std::runtime_error(std::string("root attribute '") + name + "' is missing");
    return *v;
  };
  SweepMeta m;
  const std::string fp = need_s("job_fingerprint");
  if (fp.size() != 16 || fp.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw std::runtime_error("job_fingerprint '" + fp + "' is not 16 hex digits");
  m.fingerprint = std::stoull(fp, nullptr, 16);
  m.n_designs = need_u("n_designs");
  m.chunk_size = need_u("chunk_size");
  m.n_chunks = need_u("n_chunks");
  m.mode = need_s("mode");
  m.trajectories = need_s("trajectories");
  m.best = h5::get_attr<std::int32_t>(f, "best").value_or(0);
  m.n_samples = h5::get_attr<std::int32_t>(f, "n_samples").value_or(0);
  m.v_max = h5::get_attr<double>(f, "v_max").value_or(std::numeric_limits<double>::infinity());
  m.instruction_set = h5::get_attr_string(f, "instruction_set").value_or("");
  const auto p = SweepPart::parse(need_s("shard"));
  if (!p) throw std::runtime_error("root attribute 'shard' is not \"whole\" or K/N");
  part = *p;
  std::uint64_t n = 1;
  for (const auto& key : split_lines(need_s("axes"))) {
    if (key == "design") {  // a point-by-point set's index: 0..n-1 (a partial file's `design` holds its rows)
      std::vector<double> idx(m.n_designs);
      for (std::uint64_t i = 0; i < m.n_designs; ++i) idx[i] = double(i);
      m.axes.push_back({key, std::move(idx)});
    } else if (is_index_coordinate(key)) {
      const auto v = h5::read_all<std::int64_t>(f, key);
      m.axes.push_back({key, std::vector<double>(v.begin(), v.end())});
    } else {
      m.axes.push_back({key, h5::read_all<double>(f, key)});
    }
    n *= m.axes.back().values.size();
  }
  if (m.axes.empty()) throw std::runtime_error("no axes");
  if (n != m.n_designs) throw std::runtime_error("the coordinates do not span n_designs");
  if (m.chunk_size == 0 || m.n_chunks != (m.n_designs + m.chunk_size - 1) / m.chunk_size)
    throw std::runtime_error("chunk_size and n_chunks disagree with n_designs");
  return m;
}

// Axis coordinates as dimension scales; returns their handles in order. Partial files leave out
// `design` (their own `design` is the rows' index). Final files also get the coordinate
// variables, attached to their index coordinate (CF: listed in each field's `coordinates`).
std::vector<Handle> write_axis_scales(hid_t loc, const SweepMeta& m, bool partial = false) {
  std::vector<Handle> scales;
  for (const auto& a : m.axes) {
    if (is_index_coordinate(a.key)) {
      if (partial && a.key == "design") continue;
      std::vector<std::int64_t> idx(a.values.begin(), a.values.end());
      scales.push_back(h5::write_coordinate<std::int64_t>(
          loc, a.key, idx, "1",
          a.key == "design" ? "index of the design (rows of the sampled set or point list)"
                            : "index along the zipped axes (entry k of every zipped key)"));
      continue;
    }
    const ParameterSpec* p = find_parameter(a.key);
    scales.push_back(h5::write_coordinate<double>(loc, a.key, a.values, p ? p->unit : "1",
                                                  p ? p->description : std::string_view(a.key)));
  }
  if (partial) return scales;
  for (const auto& v : m.variables) {
    std::size_t k = 0;
    while (k < m.axes.size() && m.axes[k].key != v.over) ++k;
    if (k == m.axes.size() || m.axes[k].values.size() != v.values.size())
      throw std::logic_error("coordinate variable " + v.key + " is not over a coordinate of the sweep");
    const ParameterSpec* p = find_parameter(v.key);
    Handle d = h5::write_dataset<double>(loc, v.key, {hsize_t(v.values.size())}, v.values.data(), p ? p->unit : "1",
                                         p ? p->description : std::string_view(v.key));
    h5::attach(d, scales[k], 0);
  }
  return scales;
}

// CF `coordinates` of the per-design fields: the coordinate variables' keys.
std::string coordinate_variables(const SweepMeta& m) {
  std::string s;
  for (const auto& v : m.variables) s += (s.empty() ? "" : " ") + v.key;
  return s;
}

// ---- the per-design datasets, from PW_DESIGN_FIELDS -------------------------------------------

struct FieldSet {
  std::vector<Handle> ds;  // in table order

  // dims: the design set's shape (final file) or one flat dimension (partial files).
  void create(hid_t loc, const std::vector<hsize_t>& dims) {
    ds.clear();
#define PW_X(name, type, units, long_name, flags, domain)                        \
  {                                                                             \
    Handle d = create_field<type>(loc, #name, dims); /* io/file_attributes.hpp */ \
    ds.push_back(std::move(d));                                                 \
  }
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  }
  void open(hid_t loc) {
    ds.clear();
    for (const auto& f : design_fields()) ds.push_back(h5::open_dataset(loc, std::string(f.name)));
  }
  void attach(const std::vector<hid_t>& scales) {
    for (const auto& d : ds)
      for (std::size_t k = 0; k < scales.size(); ++k) h5::attach(d, scales[k], unsigned(k));
  }
  void write(const std::vector<hsize_t>& shape, hsize_t begin, const SweepColumns& c) {
    std::size_t i = 0;
#define PW_X(name, type, ...) h5::write_linear<type>(ds[i++], shape, begin, c.size(), c.name.data());
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  }
  void read(const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, SweepColumns& c) {
    c.resize(std::size_t(n));
    std::size_t i = 0;
#define PW_X(name, type, ...) h5::read_linear<type>(ds[i++], shape, begin, n, c.name.data());
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  }
  void check_length(hsize_t n) const {
    for (const auto& d : ds) {
      hsize_t len = 1;
      for (auto x : h5::shape(d)) len *= x;
      if (len != n) throw std::runtime_error("a per-design dataset has " + std::to_string(len) + " values, expected " + std::to_string(n));
    }
  }
};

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

class StepsWriter {
 public:
  // `grid`: the design set's shape, for grid_index (final files); empty for partial files.
  // `direct`: a final file's meta: every array chunked over whole designs and written encoded
  // (final_trajectory_arrays, final_trajectory_codec); null: HDF5's pipeline, one design a chunk.
  StepsWriter(hid_t file, std::uint64_t count, int n_samples, const std::vector<hsize_t>& grid,
              const std::vector<std::string>& keys, const std::string& description, bool compress,
              const SweepMeta* direct = nullptr)
      : K_(count), ns_(n_samples), grid_(grid) {
    group_ = h5::create_group(file, "trajectories");
    h5::set_attr(group_, "description", description);
    const hsize_t K = count, chunk_k = std::max<hsize_t>(1, std::min<hsize_t>(K, 4096));
    std::vector<StackedArray> layout;
    if (direct) {
      meta_ = *direct;
      layout = final_trajectory_arrays(meta_);
      codec_ = final_trajectory_codec(meta_);
      chunker_ = std::make_unique<StackedChunker>(layout, codec_);
    }
    // the dataset of stacked array `name` (direct) or as before
    const bool f32 = direct && direct->precision == TrajectoryPrecision::Float32;
    auto make = [&](const std::string& name, hid_t type, const std::vector<hsize_t>& dims, auto tag,
                    const std::vector<hsize_t>& chunk, bool z) -> Handle {
      using T = decltype(tag);
      if (!direct) return h5::create_dataset<T>(group_, name, dims, chunk, z);
      const auto it = std::find_if(layout.begin(), layout.end(), [&](const StackedArray& a) { return a.name == name; });
      if (it == layout.end()) throw std::logic_error("no stacked array " + name);
      const hid_t t = std::is_same_v<T, double> && it->type == StackedType::F32 ? H5T_IEEE_F32LE : type;
      return create_direct_dataset(group_, name, t, dims, it->chunk_rows, it->codec(codec_));
    };
    (void)f32;
    design_ = h5::create_dataset<std::int64_t>(group_, "design", {K}, {chunk_k});  // fixed size: a fixed dimension
    h5::describe(design_, "1", "index of the stored design in the sweep (C order over the coordinates)");
    h5::set_scale(design_, "design");
    scales_ = write_step_scales(group_, n_samples);
    speed_ = make("speed", H5T_IEEE_F64LE, {K}, double{}, {chunk_k}, false);
    h5::describe(speed_, "m/s", "speed v of the step (the design's V)");
    h5::attach(speed_, design_, 0);
#define PW_X(name, type, dims, units, long_name)                                              \
  {                                                                                          \
    const StepArrayInfo info{#name, #type, dims, units, long_name};                          \
    std::vector<hsize_t> shape{K}, chunk{1};                                                 \
    for (auto d : step_array_shape(info, n_samples)) {                                       \
      shape.push_back(d);                                                                    \
      chunk.push_back(d);                                                                    \
    }                                                                                        \
    Handle d = make(#name, h5::file_type<type>(), shape, type{}, chunk, compress);          \
    write_attributes(d, step_array_attributes(info));                                        \
    h5::attach(d, design_, 0);                                                               \
    const auto dn = split_words(dims);                                                       \
    for (unsigned k = 0; k < dn.size(); ++k) h5::attach(d, scales_.of(dn[k]), k + 1);        \
    arrays_.push_back(std::move(d));                                                         \
  }
    PW_STEP_ARRAYS(PW_X)
#undef PW_X
    // What each stored design was evaluated with.
    std::vector<std::string> param_keys, units;
    for (const ParameterSpec& p : parameter_table()) {
      param_keys.emplace_back(p.key);
      units.emplace_back(p.unit);
    }
    const hsize_t P = param_keys.size(), D = kDerivedCount;
    Handle parameter = h5::write_string_coordinate(group_, "parameter", param_keys,
                                                   "parameter key (core/parameters.hpp), one per column of design_values");
    Handle derived = h5::write_string_coordinate(group_, "derived", {std::begin(kDerivedNames), std::end(kDerivedNames)},
                                                 "derived value: clearance h, swing height Delta (lift), link 2 a2, b2, I2");
    design_values_ = make("design_values", H5T_IEEE_F64LE, {K, P}, double{}, {chunk_k, P}, false);
    h5::describe(design_values_, "1",
                 "value of each parameter key for the stored design, as evaluated (the unit of column k is "
                 "line k of parameter_units); NaN: derived, not set");
    h5::set_attr(design_values_, "parameter_units", join_lines(units));
    h5::set_attr<double>(design_values_, "_FillValue", std::nan(""));  // NaN: no value
    derived_values_ = make("derived_values", H5T_IEEE_F64LE, {K, D}, double{}, {chunk_k, D}, false);
    h5::describe(derived_values_, "1",
                 "values derived for the stored design by make_model: h = rho - d, lift Delta, a2, b2, I2 "
                 "(units: line k of derived_units)");
    h5::set_attr(derived_values_, "derived_units", join_lines({std::begin(kDerivedUnits), std::end(kDerivedUnits)}));
    h5::attach(design_values_, design_, 0);
    h5::attach(design_values_, parameter, 1);
    h5::attach(derived_values_, design_, 0);
    h5::attach(derived_values_, derived, 1);
    if (!grid_.empty()) {
      const hsize_t d = grid_.size();
      Handle axis_dim = h5::write_string_coordinate(group_, "axis_dim", keys, "sweep axis (coordinate key)");
      grid_index_ = make("grid_index", H5T_STD_I64LE, {K, d}, std::int64_t{}, {chunk_k, d}, false);
      h5::describe(grid_index_, "1", "multi-index of the design along each coordinate");
      h5::attach(grid_index_, design_, 0);
      h5::attach(grid_index_, axis_dim, 1);
    }
  }

  // The datasets in final_trajectory_arrays order (direct mode).
  std::vector<hid_t> stacked_datasets() const {
    std::vector<hid_t> v{speed_};
    for (const auto& a : arrays_) v.push_back(a);
    v.push_back(design_values_);
    v.push_back(derived_values_);
    v.push_back(grid_index_);
    return v;
  }

  // Stores encoded chunks (direct mode), each verified against its own Fletcher32 first.
  void store(const std::vector<EncodedChunkRun>& runs) {
    const std::vector<hid_t> ds = stacked_datasets();
    const auto& layout = chunker_->arrays();
    for (std::size_t a = 0; a < runs.size(); ++a) {
      std::vector<hsize_t> offset(h5::shape(ds[a]).size(), 0);
      for (std::size_t k = 0; k < runs[a].chunks.size(); ++k) {
        const EncodedChunk& c = runs[a].chunks[k];
        if (c.bytes.empty()) continue;  // an empty open chunk
        if (!chunk_checksum_ok(c.bytes))
          throw std::runtime_error(layout[a].name + ": an encoded chunk fails its Fletcher32 checksum");
        offset[0] = (runs[a].first_chunk + k) * layout[a].chunk_rows;
        write_encoded_chunk(ds[a], offset, c);
      }
    }
  }

  void set_runner(EncodeRunner r) { runner_ = std::move(r); }

  // A partial file's steps with their step arrays' chunks as another partial file stores them
  // (verified by the reader): the chunks copied as they are (H5Dwrite_chunk), the rest written.
  void append_stored(const StoredSteps& st) {
    const StackedSteps& s = st.rows;
    const hsize_t k = s.count();
    if (k == 0) return;
    if (chunker_ || !grid_.empty()) throw std::logic_error("stored step chunks are a partial file's");
    if (next_ + k > K_) throw std::logic_error("more trajectories than announced");
    if (s.n_samples != ns_) throw std::logic_error("trajectory sample count mismatch");
    if (st.chunks.size() != arrays_.size()) throw std::logic_error("stored steps: one chunk list per step array");
    for (std::size_t a = 0; a < arrays_.size(); ++a) {
      if (st.chunks[a].size() != k) throw std::logic_error("stored steps: one chunk per step");
      std::vector<hsize_t> offset(h5::shape(arrays_[a]).size(), 0);
      for (hsize_t j = 0; j < k; ++j) {
        offset[0] = next_ + j;  // one design per chunk
        write_encoded_chunk(arrays_[a], offset, st.chunks[a][j]);
      }
    }
    write_rows(s);
  }

  // Chunks the workers encoded (direct mode): rows [next_, next_ + e.n_rows).
  void append_encoded(const EncodedSteps& e) {
    if (!chunker_) throw std::logic_error("encoded steps for a file without direct chunks");
    if (e.first_row != next_) throw std::runtime_error("encoded steps out of order");
    if (next_ + e.n_rows > K_) throw std::logic_error("more trajectories than announced");
    if (e.n_rows > 0) {
      std::vector<std::int64_t> design(e.design.begin(), e.design.end());
      h5::write_box<std::int64_t>(design_, {next_}, {e.n_rows}, design.data());
    }
    store(e.runs);
    next_ += e.n_rows;
    saved_open_ = e.open;
    chunker_synced_ = false;
  }

  void append(const StackedSteps& s) {
    const hsize_t k = s.count();
    if (k == 0) return;
    if (next_ + k > K_) throw std::logic_error("more trajectories than announced");
    if (s.n_samples != ns_) throw std::logic_error("trajectory sample count mismatch");
    if (chunker_) {  // encode (runner's threads), then store
      sync_chunker();
      std::vector<std::int64_t> design(s.design.begin(), s.design.end());
      h5::write_box<std::int64_t>(design_, {next_}, {k}, design.data());
      std::vector<std::int64_t> gi;
      const std::size_t tasks = chunker_->add(trajectory_rows(s, next_, meta_, gi));
      runner_(tasks, [&](std::size_t t, ChunkScratch& scratch) { chunker_->encode(t, scratch); });
      store(chunker_->take());
      next_ += k;
      return;
    }
    std::size_t i = 0;
#define PW_X(name, type, ...)                                                          \
  {                                                                                   \
    std::vector<hsize_t> shape = h5::shape(arrays_[i]), start(shape.size(), 0);       \
    start[0] = next_;                                                                 \
    shape[0] = k;                                                                     \
    h5::write_box<type>(arrays_[i], start, shape, s.name.data());                     \
    ++i;                                                                              \
  }
    PW_STEP_ARRAYS(PW_X)
#undef PW_X
    write_rows(s);
  }

  // All of steps [next_, next_ + s.count()) but the step arrays: design, speed, design_values,
  // derived_values, grid_index; then next_ moves past them.
  void write_rows(const StackedSteps& s) {
    const hsize_t k = s.count();
    std::vector<std::int64_t> design(s.design.begin(), s.design.end());
    h5::write_box<std::int64_t>(design_, {next_}, {k}, design.data());
    h5::write_box<double>(speed_, {next_}, {k}, s.speed.data());
    h5::write_box<double>(design_values_, {next_, 0}, {k, hsize_t(parameter_count())}, s.design_values.data());
    h5::write_box<double>(derived_values_, {next_, 0}, {k, hsize_t(kDerivedCount)}, s.derived_values.data());
    if (!grid_.empty()) {
      const hsize_t d = grid_.size();
      std::vector<std::int64_t> gi(k * d);
      for (hsize_t r = 0; r < k; ++r) {
        std::uint64_t l = s.design[r];
        for (hsize_t j = d; j-- > 0;) {
          gi[r * d + j] = std::int64_t(l % grid_[j]);
          l /= grid_[j];
        }
      }
      h5::write_box<std::int64_t>(grid_index_, {next_, 0}, {k, d}, gi.data());
    }
    next_ += k;
  }

  void finish() {
    if (next_ != K_) throw std::logic_error("fewer trajectories written than announced");
    if (!chunker_) return;
    // the edge chunks: the open rows, zero-padded, with the final pipeline
    sync_chunker();
    const std::vector<EncodedChunk> edge = chunker_->encode_open();
    std::vector<EncodedChunkRun> runs(edge.size());
    for (std::size_t a = 0; a < edge.size(); ++a) {
      runs[a].first_chunk = chunker_->open_chunk(a);
      if (chunker_->open_rows(a) > 0) runs[a].chunks.push_back(edge[a]);
    }
    store(runs);
  }

 private:
  // After encoded steps: the chunker continues from their saved open chunks.
  void sync_chunker() {
    if (chunker_synced_) return;
    chunker_->restore(next_, saved_open_.empty() ? std::vector<EncodedChunk>(chunker_->arrays().size()) : saved_open_,
                      saved_open_codec());
    chunker_synced_ = true;
  }

  SweepMeta meta_;
  ChunkCodec codec_;
  std::unique_ptr<StackedChunker> chunker_;
  EncodeRunner runner_ = serial_encode_runner();
  std::vector<EncodedChunk> saved_open_;
  bool chunker_synced_ = true;
  hsize_t K_ = 0, next_ = 0;
  int ns_ = 0;
  std::vector<hsize_t> grid_;
  Handle group_, design_, speed_, design_values_, derived_values_, grid_index_;
  StepScales scales_;
  std::vector<Handle> arrays_;
};

// Reads steps [i0, i0 + k) of a /trajectories group (without `step_arrays`: all but the step
// arrays).
void read_steps_rows(hid_t g, hsize_t i0, hsize_t k, int n_samples, StackedSteps& out, bool step_arrays = true) {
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

}  // namespace

// ---- partial files -----------------------------------------------------------------------------

struct PartialWriter::Impl {
  hid_t file = -1;
  SweepMeta meta;
  std::vector<std::uint64_t> chunks;
  std::vector<double> chunk_seconds;
  hsize_t n_rows = 0, row = 0;
  FieldSet fields;
  Handle design;
  std::unique_ptr<StepsWriter> steps;
  bool encoded = false;  // steps come encoded (EncodedSteps), kept as they are
};

PartialWriter::PartialWriter(hid_t file, const Job& job, const SweepMeta& meta, const SweepPart& part, bool chunk_file,
                             const std::vector<std::uint64_t>& chunks, std::uint64_t n_rows, std::uint64_t n_steps,
                             bool encoded)
    : impl_(new Impl) {
  try {
    auto& I = *impl_;
    I.file = file;
    I.meta = meta;
    I.chunks = chunks;
    I.n_rows = n_rows;
    I.encoded = encoded;
    write_common_attributes(file, "sweep_partial", job, meta.instruction_set);
    meta_attributes(file, meta, part);
    h5::set_attr(file, "part", chunk_file ? "chunk" : "shard");
    if (!part.whole()) {
      h5::set_attr<std::int32_t>(file, "shard_index", part.shard_index);
      h5::set_attr<std::int32_t>(file, "shard_count", part.shard_count);
    }
    write_axis_scales(file, meta, true);
    Handle cds = h5::write_coordinate<std::uint64_t>(file, "chunk", chunks, "1", "chunks of the sweep held by this file");
    I.design = h5::create_dataset<std::int64_t>(file, "design", {hsize_t(n_rows)});
    h5::describe(I.design, "1", "index of each row's design in the sweep (C order over the coordinates)");
    h5::set_scale(I.design, "design");
    I.fields.create(file, {hsize_t(n_rows)});
    I.fields.attach({hid_t(I.design)});
    if (I.encoded) {
      h5::set_attr<std::uint64_t>(file, "n_steps", n_steps);
    } else if (meta.trajectories != "none")
      I.steps = std::make_unique<StepsWriter>(file, n_steps, meta.n_samples, std::vector<hsize_t>{},
                                              std::vector<std::string>{},
                                              meta.trajectories == "best" ? "steps of each chunk's best designs"
                                                                          : "steps of every design with V > 0",
                                              false);
  } catch (...) {
    delete impl_;
    throw;
  }
}

PartialWriter::~PartialWriter() { delete impl_; }

void PartialWriter::write_chunk(const ChunkResult& c) {
  auto& I = *impl_;
  const hsize_t n = c.columns.size();
  if (I.row + n > I.n_rows) throw std::logic_error("partial file rows overflow");
  std::vector<std::int64_t> design(n);
  for (hsize_t i = 0; i < n; ++i) design[i] = std::int64_t(c.begin + i);
  h5::write_box<std::int64_t>(I.design, {I.row}, {n}, design.data());
  I.fields.write({I.n_rows}, I.row, c.columns);
  if (I.encoded) {
    if (!c.encoded || I.chunks.size() != 1) throw std::logic_error("encoded steps: one chunk with its encoded steps");
    write_encoded_steps(I.file, final_trajectory_arrays(I.meta), *c.encoded);
  } else if (I.steps && c.stored) {
    I.steps->append_stored(*c.stored);
  } else if (I.steps) {
    I.steps->append(c.steps);
  }
  I.chunk_seconds.push_back(c.compute_seconds);
  I.row += n;
}

void PartialWriter::finish(const SweepTiming& timing) {
  auto& I = *impl_;
  if (I.row != I.n_rows || I.chunk_seconds.size() != I.chunks.size()) throw std::logic_error("partial file incomplete");
  if (I.steps) I.steps->finish();
  I.steps.reset();
  Handle ds = h5::write_dataset<double>(I.file, "chunk_compute_seconds", {hsize_t(I.chunks.size())},
                                        I.chunk_seconds.data(), "s", "compute time of each chunk");
  h5::attach(ds, Handle(h5::open_dataset(I.file, "chunk")), 0);
  ds.reset();
  timing_attributes(I.file, timing);
  h5::set_attr(I.file, "complete", "yes");  // last: a file without it is unfinished
  I.fields = FieldSet{};
  I.design.reset();
}

void write_chunk_file(const std::string& path, const Job& job, const SweepMeta& meta, const SweepPart& part,
                      const ChunkResult& chunk) {
  const std::string tmp = path + ".tmp";
  Handle f;
  try {
    f = h5::create_file(tmp);
    {
      PartialWriter w(f, job, meta, part, true, {chunk.chunk}, chunk.columns.size(), chunk.step_count(),
                      chunk.encoded.has_value());
      w.write_chunk(chunk);
      SweepTiming t;
      t.compute_seconds = chunk.compute_seconds;
      w.finish(t);
    }
    h5::close_file(f, tmp);
  } catch (const h5::H5Error& e) {
    f.reset();
    std::remove(tmp.c_str());
    throw_write_error(path, e);
  } catch (...) {
    f.reset();
    std::remove(tmp.c_str());
    throw;
  }
  try {
    commit_file(tmp, path, true);  // in the run's locked chunk directory: a stale chunk is replaced
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

namespace {
PartialInfo read_partial_open(hid_t f) {
  PartialInfo s;
  s.meta = read_meta(f, s.part);
  const std::string part = h5::get_attr_string(f, "part").value_or("");
  if (part != "chunk" && part != "shard") throw std::runtime_error("root attribute 'part' is not chunk/shard");
  s.chunk_file = part == "chunk";
  s.threads = h5::get_attr<std::int32_t>(f, "threads").value_or(1);
  s.chunks = h5::read_all<std::uint64_t>(f, "chunk");
  s.chunk_compute_seconds = h5::read_all<double>(f, "chunk_compute_seconds");
  if (s.chunk_compute_seconds.size() != s.chunks.size()) throw std::runtime_error("chunk_compute_seconds has the wrong length");
  std::uint64_t rows = 0;
  for (std::size_t i = 0; i < s.chunks.size(); ++i) {
    const std::uint64_t c = s.chunks[i];
    if (c >= s.meta.n_chunks || (i > 0 && c <= s.chunks[i - 1])) throw std::runtime_error("chunk index out of range");
    rows += std::min(s.meta.n_designs, (c + 1) * s.meta.chunk_size) - c * s.meta.chunk_size;
  }
  {
    Handle d = h5::open_dataset(f, "design");
    const auto sh = h5::shape(d);
    s.n_rows = sh.empty() ? 0 : sh[0];
  }
  if (rows != s.n_rows) throw std::runtime_error("the rows do not match the chunks held");
  s.encoded_steps = has_encoded_steps(f);
  if (s.encoded_steps && (!s.chunk_file || s.chunks.size() != 1)) throw std::runtime_error("encoded steps outside a chunk file");
  s.n_steps = s.encoded_steps ? h5::get_attr<std::uint64_t>(f, "n_steps").value_or(0) : read_step_index(f).size();
  s.pipewalker_version = h5::get_attr_string(f, "pipewalker_version").value_or("");
  s.job_text = h5::get_attr_string(f, "job_text").value_or("");
  s.job_path = h5::get_attr_string(f, "job_path").value_or("");
  s.job_overrides = h5::get_attr_string(f, "job_overrides").value_or("");
  return s;
}
}  // namespace

namespace {
// Checks kind and completeness of an open file and reads its description.
PartialInfo read_partial_checked(hid_t f, const std::string& path) {
  const std::string kind = h5::get_attr_string(f, "kind").value_or("");
  if (kind != "sweep_partial")
    throw InputError("'" + path + "' is not a partial sweep file (kind \"" + kind + "\", expected \"sweep_partial\")");
  if (h5::get_attr_string(f, "complete") != "yes") throw DamagedFile(path, "unfinished (no complete = yes)");
  try {
    return read_partial_open(f);
  } catch (const h5::H5Error& e) {
    throw DamagedFile(path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(path, e.what());
  }
}
}  // namespace

PartialInfo read_partial_info(const std::string& path) {
  auto f = h5::try_open_file(path);
  if (!f) throw DamagedFile(path, "cannot open it as an HDF5 file");
  return read_partial_checked(*f, path);
}

struct PartialReader::Impl {
  std::string path;
  Handle file;
  PartialInfo info;
  FieldSet fields;
  Handle design;
  std::vector<std::int64_t> step_design;
};

PartialReader::PartialReader(const std::string& path) : impl_(new Impl) {
  try {
    impl_->path = path;
    auto f = h5::try_open_file(path);
    if (!f) throw DamagedFile(path, "cannot open it as an HDF5 file");
    impl_->file = std::move(*f);
    impl_->info = read_partial_checked(impl_->file, path);
    try {
      impl_->fields.open(impl_->file);
      impl_->fields.check_length(impl_->info.n_rows);
      impl_->design = h5::open_dataset(impl_->file, "design");
      impl_->step_design = read_step_index(impl_->file);
      if (impl_->info.encoded_steps)
        for (std::uint64_t d : read_encoded_design(impl_->file)) impl_->step_design.push_back(std::int64_t(d));
      if (impl_->info.meta.trajectories != "none" && !impl_->info.encoded_steps && !h5::exists(impl_->file, "trajectories"))
        throw std::runtime_error("no /trajectories");
      for (std::size_t i = 1; i < impl_->step_design.size(); ++i)
        if (impl_->step_design[i] <= impl_->step_design[i - 1])
          throw std::runtime_error("trajectory design indices not ascending");
    } catch (const h5::H5Error& e) {
      throw DamagedFile(path, e.what());
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const InputError*>(&e)) throw;
      throw DamagedFile(path, e.what());
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}
PartialReader::~PartialReader() { delete impl_; }
const PartialInfo& PartialReader::info() const { return impl_->info; }
const std::string& PartialReader::path() const { return impl_->path; }

void PartialReader::read_rows(std::uint64_t row, std::uint64_t n, std::uint64_t first_design, SweepColumns& columns) {
  auto& I = *impl_;
  try {
    if (row + n > I.info.n_rows) throw std::runtime_error("rows out of range");
    I.fields.read({hsize_t(I.info.n_rows)}, row, n, columns);
    std::vector<std::int64_t> design(n);
    h5::read_box<std::int64_t>(I.design, {row}, {n}, design.data());
    for (std::uint64_t i = 0; i < n; ++i)
      if (design[i] != std::int64_t(first_design + i))
        throw std::runtime_error("design index " + std::to_string(design[i]) + " at row " + std::to_string(row + i) +
                                 ", expected " + std::to_string(first_design + i));
  } catch (const h5::H5Error& e) {
    throw DamagedFile(I.path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(I.path, e.what());
  }
  if (auto why = check_columns(columns, I.info.meta.v_max, row)) throw DamagedFile(I.path, *why);
}

void PartialReader::read_steps(std::uint64_t lo, std::uint64_t hi, StackedSteps& steps) {
  auto& I = *impl_;
  if (I.info.encoded_steps) throw std::logic_error("read_steps of a chunk file with encoded steps");
  const auto& d = I.step_design;
  const auto b = std::lower_bound(d.begin(), d.end(), std::int64_t(lo));
  const auto e = std::lower_bound(d.begin(), d.end(), std::int64_t(hi));
  if (b == e) return;
  // Into `steps` itself when it is empty (a chunk at a time: its buffers are reused, nothing
  // copied twice); else into a scratch set appended after it is verified.
  const bool in_place = steps.count() == 0;
  StackedSteps scratch;
  StackedSteps& got = in_place ? steps : scratch;
  try {
    try {
      Handle g = h5::open_group(I.file, "trajectories");
      read_steps_rows(g, hsize_t(b - d.begin()), hsize_t(e - b), I.info.meta.n_samples, got);
    } catch (const h5::H5Error& ex) {
      throw DamagedFile(I.path, ex.what());
    } catch (const std::runtime_error& ex) {
      throw DamagedFile(I.path, ex.what());
    }
    if (auto why = check_steps(got, I.info.meta.n_designs, I.info.meta.v_max, true)) throw DamagedFile(I.path, *why);
  } catch (...) {
    if (in_place) steps.clear();  // nothing unverified handed over
    throw;
  }
  if (!in_place)
    for (std::size_t i = 0; i < got.count(); ++i) steps.append(got, i);
}

void PartialReader::read_stored_steps(std::uint64_t lo, std::uint64_t hi, StoredSteps& out, const EncodeRunner& runner) {
  auto& I = *impl_;
  if (I.info.encoded_steps) throw std::logic_error("read_stored_steps of a chunk file with encoded steps");
  const std::vector<StackedArray> layout = partial_step_arrays(I.info.meta.n_samples);
  out.rows.clear();
  out.rows.n_samples = I.info.meta.n_samples;
  out.chunks.assign(layout.size(), {});
  const auto& d = I.step_design;
  const auto b = std::lower_bound(d.begin(), d.end(), std::int64_t(lo));
  const auto e = std::lower_bound(d.begin(), d.end(), std::int64_t(hi));
  if (b == e) return;
  const hsize_t i0 = hsize_t(b - d.begin()), k = hsize_t(e - b);
  auto damaged = [&](const std::string& why) {
    out.rows.clear();
    out.chunks.assign(layout.size(), {});
    return DamagedFile(I.path, why);
  };
  try {
    Handle g = h5::open_group(I.file, "trajectories");
    read_steps_rows(g, i0, k, I.info.meta.n_samples, out.rows, false);
    for (std::size_t a = 0; a < layout.size(); ++a) {
      Handle ds = h5::open_dataset(g, layout[a].name);
      std::vector<hsize_t> shape = h5::shape(ds), offset(shape.size(), 0);
      hsize_t per = 1;
      for (std::size_t r = 1; r < shape.size(); ++r) per *= shape[r];
      if (shape.empty() || shape[0] < i0 + k || per != layout[a].row_values)
        throw std::runtime_error("trajectory array " + layout[a].name + " has the wrong shape");
      out.chunks[a].reserve(std::size_t(k));
      for (hsize_t j = 0; j < k; ++j) {
        offset[0] = i0 + j;
        out.chunks[a].push_back(read_encoded_chunk(ds, offset));
      }
    }
  } catch (const h5::H5Error& ex) {
    throw damaged(ex.what());
  } catch (const std::runtime_error& ex) {
    throw damaged(ex.what());
  }
  if (auto why = check_step_rows(out.rows, I.info.meta.n_designs, I.info.meta.v_max, true)) throw damaged(*why);
  // Every chunk: all filters applied, its size, its Fletcher32, supporting 0/1; on the workers.
  std::mutex m;
  std::string problem;
  runner(std::size_t(k), [&](std::size_t j, ChunkScratch&) {
    for (std::size_t a = 0; a < layout.size(); ++a) {
      const EncodedChunk& c = out.chunks[a][j];
      const std::size_t raw = layout[a].row_bytes();
      std::string why;
      if (c.filter_mask != 0 || c.bytes.size() != raw + 4)
        why = "trajectory array " + layout[a].name + ": a stored chunk of the wrong size";
      else if (!chunk_checksum_ok(c.bytes))
        why = "trajectory array " + layout[a].name + ": a chunk fails its Fletcher32 checksum";
      else if (layout[a].type == StackedType::U8 &&
               std::any_of(c.bytes.begin(), c.bytes.begin() + std::ptrdiff_t(raw), [](std::uint8_t v) { return v > 1; }))
        why = "trajectory " + layout[a].name + " is not 0/1";
      if (!why.empty()) {
        std::lock_guard<std::mutex> lock(m);
        if (problem.empty()) problem = why + " (step " + std::to_string(i0 + j) + ")";
        return;
      }
    }
  });
  if (!problem.empty()) throw damaged(problem);
}

std::uint64_t PartialReader::count_steps(std::uint64_t lo, std::uint64_t hi) const {
  if (impl_->info.encoded_steps) return impl_->info.n_steps;  // one chunk's
  const auto& d = impl_->step_design;
  return std::uint64_t(std::lower_bound(d.begin(), d.end(), std::int64_t(hi)) -
                       std::lower_bound(d.begin(), d.end(), std::int64_t(lo)));
}

EncodedSteps PartialReader::read_encoded(const SweepMeta& meta) {
  auto& I = *impl_;
  if (!I.info.encoded_steps) throw std::logic_error("read_encoded of a file without encoded steps");
  try {
    EncodedSteps e = read_encoded_steps(I.file, final_trajectory_arrays(meta));
    if (e.n_rows != I.info.n_steps) throw std::runtime_error("encoded steps hold " + std::to_string(e.n_rows) + " steps, expected " + std::to_string(I.info.n_steps));
    return e;
  } catch (const h5::H5Error& ex) {
    throw DamagedFile(I.path, ex.what());
  } catch (const std::runtime_error& ex) {
    throw DamagedFile(I.path, ex.what());
  }
}

std::vector<std::uint64_t> PartialReader::step_designs() const {
  return std::vector<std::uint64_t>(impl_->step_design.begin(), impl_->step_design.end());
}

void PartialReader::verify(std::uint64_t chunk_size, const SweepMeta& meta) {
  const auto& info = impl_->info;
  if (info.encoded_steps) {
    SweepColumns cols;
    const std::uint64_t c = info.chunks.at(0), b = c * chunk_size, e = std::min(info.meta.n_designs, b + chunk_size);
    read_rows(0, e - b, b, cols);
    read_encoded(meta);
    return;
  }
  std::uint64_t row = 0;
  SweepColumns cols;
  StackedSteps steps;
  for (std::uint64_t c : info.chunks) {
    const std::uint64_t b = c * chunk_size, e = std::min(info.meta.n_designs, b + chunk_size);
    read_rows(row, e - b, b, cols);
    steps.clear();
    read_steps(b, e, steps);
    row += e - b;
  }
  if (steps.count() + 0 > info.n_steps) throw DamagedFile(impl_->path, "more steps than stored");
}

// ---- final sweep file --------------------------------------------------------------------------

struct SweepFileWriter::Impl {
  hid_t file = -1;
  SweepMeta meta;
  std::vector<hsize_t> shape;
  FieldSet fields;
  std::unique_ptr<StepsWriter> steps;
  EncodeRunner runner;
};

SweepFileWriter::SweepFileWriter(hid_t file, const Job& job, const SweepMeta& meta) : impl_(new Impl) {
  try {
    impl_->meta = meta;
    impl_->file = file;
    write_common_attributes(file, "sweep", job, meta.instruction_set);
    meta_attributes(file, meta, SweepPart{});
    impl_->shape = grid_shape(meta);
    std::vector<Handle> scales = write_axis_scales(file, meta);
    impl_->fields.create(file, impl_->shape);
    std::vector<hid_t> ids;
    for (const auto& s : scales) ids.push_back(s);
    impl_->fields.attach(ids);
    if (const std::string cv = coordinate_variables(meta); !cv.empty())
      for (const auto& d : impl_->fields.ds) h5::set_attr(d, "coordinates", cv);
  } catch (...) {
    delete impl_;
    throw;
  }
}

SweepFileWriter::~SweepFileWriter() { delete impl_; }

void SweepFileWriter::write(std::uint64_t begin, const SweepColumns& columns) {
  impl_->fields.write(impl_->shape, begin, columns);
}

void SweepFileWriter::begin_steps(std::uint64_t count) {
  const auto& m = impl_->meta;
  impl_->steps = std::make_unique<StepsWriter>(
      impl_->file, count, m.n_samples, impl_->shape, axis_keys(m),
      m.trajectories == "best" ? "steps at speed V of the designs of highest V (V descending)"
                               : "steps at speed V of every design with a step (V > 0)",
      true, &m);
  if (impl_->runner) impl_->steps->set_runner(impl_->runner);
}

void SweepFileWriter::write_encoded_steps(const EncodedSteps& steps) {
  if (!impl_->steps) throw std::logic_error("write_encoded_steps before begin_steps");
  impl_->steps->append_encoded(steps);
}

void SweepFileWriter::set_encode_runner(EncodeRunner runner) {
  impl_->runner = std::move(runner);
  if (impl_->steps) impl_->steps->set_runner(impl_->runner);
}

void SweepFileWriter::write_steps(const StackedSteps& steps) {
  if (!impl_->steps) throw std::logic_error("write_steps before begin_steps");
  impl_->steps->append(steps);
}

void SweepFileWriter::finish(const SweepTiming& timing) {
  if (impl_->steps) impl_->steps->finish();
  timing_attributes(impl_->file, timing);
  impl_->steps.reset();
  impl_->fields = FieldSet{};
}

// ---- reading -----------------------------------------------------------------------------------

SweepFileContents read_sweep_file(const std::string& path, const std::string& role) {
  const std::string who = role.empty() ? "'" + path + "'" : role + " '" + path + "'";
  auto f = h5::try_open_file(path);
  if (!f) throw InputError(who + ": cannot open as an HDF5 file");
  SweepFileContents c;
  c.kind = h5::get_attr_string(*f, "kind").value_or("");
  if (c.kind != "sweep")
    throw InputError(who + ": a file of kind '" + c.kind + "', expected a sweep file (kind 'sweep')");
  SweepMeta meta;
  try {
    meta = read_meta(*f, c.part);
    c.axes = meta.axes;
    c.instruction_set = meta.instruction_set;
    FieldSet fs;
    fs.open(*f);
    fs.check_length(meta.n_designs);
    fs.read(grid_shape(meta), 0, meta.n_designs, c.columns);
    // Coordinate variables: named by the fields' CF `coordinates`, each over an index coordinate.
    const std::string cv = h5::get_attr_string(Handle(h5::open_dataset(*f, "V")), "coordinates").value_or("");
    for (std::size_t p = 0; p < cv.size();) {
      std::size_t q = cv.find(' ', p);
      if (q == std::string::npos) q = cv.size();
      if (q > p) {
        CoordinateVariable v{cv.substr(p, q - p), "", h5::read_all<double>(*f, cv.substr(p, q - p))};
        for (const auto& a : meta.axes)
          if (is_index_coordinate(a.key) && a.values.size() == v.values.size()) v.over = a.key;
        if (v.over.empty()) throw std::runtime_error("coordinate variable " + v.key + " is not over design or zip");
        c.variables.push_back(std::move(v));
      }
      p = q + 1;
    }
  } catch (const h5::H5Error& e) {
    throw DamagedFile(path, e.what());
  } catch (const std::runtime_error& e) {
    throw DamagedFile(path, e.what());
  }
  if (!c.part.whole()) throw InputError(who + ": holds shard " + c.part.text() + ", not a whole sweep");
  if (auto why = check_columns(c.columns, meta.v_max)) throw DamagedFile(path, *why);
  return c;
}

std::optional<std::string> read_root_string_attribute(const std::string& path, const std::string& name) {
  auto f = h5::try_open_file(path);
  if (!f) return std::nullopt;
  try {
    return h5::get_attr_string(*f, name);
  } catch (const h5::H5Error&) {
    return std::nullopt;
  }
}

std::optional<FileVersions> read_file_versions(const std::string& path) {
  auto f = h5::try_open_file(path);
  if (!f) return std::nullopt;
  FileVersions v;
  try {
    v.pipewalker_version = h5::get_attr_string(*f, "pipewalker_version").value_or("");
    v.format_version = h5::get_attr<std::int32_t>(*f, "format_version").value_or(0);
  } catch (const h5::H5Error&) {  // an attribute of another type: as good as missing
  }
  return v;
}

std::string join_instruction_sets(const std::vector<std::string>& lists) {
  std::vector<std::string> distinct;
  for (const auto& list : lists)
    for (std::size_t p = 0; p <= list.size();) {
      std::size_t q = list.find(", ", p);
      if (q == std::string::npos) q = list.size();
      const std::string one = list.substr(p, q - p);
      if (!one.empty() && std::find(distinct.begin(), distinct.end(), one) == distinct.end()) distinct.push_back(one);
      p = q + 2;
    }
  std::string joined;
  for (const auto& one : distinct) joined += (joined.empty() ? "" : ", ") + one;
  return joined;
}

}  // namespace pw
