// pipewalker/io/steps_writer.hpp — the /trajectories group of a sweep file (internal to the
// sweep-file sources): a partial file's one design a chunk through HDF5's pipeline, or a final
// file's chunks of many designs encoded outside HDF5 and written directly (io/stacked_chunks.hpp).
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/parameters.hpp"
#include "io/step_file.hpp"
#include "io/sweep_file_parts.hpp"

namespace pw::sweep_io {

class StepsWriter {
 public:
  // `grid`: the design set's shape, for grid_index (final files); empty for partial files.
  // `direct`: a final file's meta: every array chunked over whole designs and written encoded
  // (final_trajectory_arrays, final_trajectory_codec); null: HDF5's pipeline, one design a chunk.
  // `count`: the steps to come; a final file's may be unknown (nullopt): its arrays grow as steps
  // come (extendible along `design`, as every direct array is) and the `design` coordinate, of a
  // fixed size, is written by finish() (the steps' design indices kept until then, 8 bytes each).
  StepsWriter(hid_t file, std::optional<std::uint64_t> count, int n_samples, const std::vector<hsize_t>& grid,
              const std::vector<std::string>& keys, const std::string& description, bool compress,
              const SweepMeta* direct = nullptr)
      : K_(count), direct_(direct != nullptr), ns_(n_samples), grid_(grid) {
    if (!count && !direct) throw std::logic_error("steps of a partial file: their count is needed first");
    group_ = h5::create_group(file, "trajectories");
    h5::set_attr(group_, "description", description);
    // direct arrays start empty and grow; the others are written into their final size
    const hsize_t K = direct ? 0 : *count, chunk_k = std::max<hsize_t>(1, std::min<hsize_t>(K, 4096));
    std::vector<StackedArray> layout;
    if (direct) {
      meta_ = *direct;
      layout = final_trajectory_arrays(meta_);
      codec_ = final_trajectory_codec(meta_);
      layout_ = layout;  // the chunker itself made when first needed (encoded steps need none)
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
    if (!direct_) make_design_scale(K);
    scales_ = write_step_scales(group_, n_samples);
    speed_ = make("speed", H5T_IEEE_F64LE, {K}, double{}, {chunk_k}, false);
    h5::describe(speed_, "m/s", "speed v of the step (the design's V)");
    attach_design(speed_);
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
    attach_design(d);                                                                        \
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
    attach_design(design_values_);
    h5::attach(design_values_, parameter, 1);
    attach_design(derived_values_);
    h5::attach(derived_values_, derived, 1);
    if (!grid_.empty()) {
      const hsize_t d = grid_.size();
      Handle axis_dim = h5::write_string_coordinate(group_, "axis_dim", keys, "sweep axis (coordinate key)");
      grid_index_ = make("grid_index", H5T_STD_I64LE, {K, d}, std::int64_t{}, {chunk_k, d}, false);
      h5::describe(grid_index_, "1", "multi-index of the design along each coordinate");
      attach_design(grid_index_);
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

  // Stores encoded chunks (direct mode): encoded in this process, or read back from a chunk file
  // by read_encoded_steps, which verified each one's own Fletcher32 (not again here: 1.3 % of a
  // trajectories "all" sweep's CPU went into checking bytes just computed). With `addresses`:
  // where each chunk now lies in the file ([array][chunk], as HDF5's chunk index has it).
  void store(const std::vector<EncodedChunkRun>& runs, std::vector<std::vector<std::uint64_t>>* addresses = nullptr) {
    const std::vector<hid_t> ds = stacked_datasets();
    const auto& layout = layout_;
    if (addresses) addresses->assign(runs.size(), {});
    for (std::size_t a = 0; a < runs.size(); ++a) {
      std::vector<hsize_t> offset(h5::shape(ds[a]).size(), 0);
      for (std::size_t k = 0; k < runs[a].chunks.size(); ++k) {
        const EncodedChunk& c = runs[a].chunks[k];
        if (c.bytes.empty()) continue;  // an empty open chunk
        offset[0] = (runs[a].first_chunk + k) * layout[a].chunk_rows;
        write_encoded_chunk(ds[a], offset, c);
        if (addresses) (*addresses)[a].push_back(chunk_address(ds[a], offset, c));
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
    if (direct_ || !grid_.empty()) throw std::logic_error("stored step chunks are a partial file's");
    if (next_ + k > *K_) throw std::logic_error("more trajectories than announced");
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

  // Chunks the workers encoded (direct mode): rows [next_, next_ + e.n_rows). Returns the byte
  // address of each of e's completed chunks in the file ([array][chunk]).
  std::vector<std::vector<std::uint64_t>> append_encoded(const EncodedSteps& e) {
    if (!direct_) throw std::logic_error("encoded steps for a file without direct chunks");
    if (e.first_row != next_) throw std::runtime_error("encoded steps out of order");
    if (K_ && next_ + e.n_rows > *K_) throw std::logic_error("more trajectories than announced");
    if (e.design.size() != e.n_rows) throw std::logic_error("encoded steps: one design index per row expected");
    design_rows_.insert(design_rows_.end(), e.design.begin(), e.design.end());
    grow(next_ + e.n_rows);
    std::vector<std::vector<std::uint64_t>> addresses;
    store(e.runs, &addresses);
    next_ += e.n_rows;
    chunker_synced_ = false;
    final_edge_ = e.edge;  // the edges after these rows, if they are the last
    final_edge_row_ = next_;
    return addresses;
  }

  void append(const StackedSteps& s) {
    const hsize_t k = s.count();
    if (k == 0) return;
    if (K_ && next_ + k > *K_) throw std::logic_error("more trajectories than announced");
    if (s.n_samples != ns_) throw std::logic_error("trajectory sample count mismatch");
    if (direct_) {  // encode (runner's threads), then store
      sync_chunker();
      design_rows_.insert(design_rows_.end(), s.design.begin(), s.design.end());
      grow(next_ + k);
      std::vector<std::int64_t> gi;
      StackedChunker& c = chunker();
      const std::size_t tasks = c.add(trajectory_rows(s, next_, meta_, gi));
      runner_(tasks, [&](std::size_t t, ChunkScratch& scratch) { c.encode(t, scratch); });
      store(c.take());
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
    if (K_ && next_ != *K_) throw std::logic_error("fewer trajectories written than announced");
    if (!direct_) return;
    // the edge chunks: the open rows, zero-padded, with the final pipeline (from the workers when
    // the last encoded steps brought them)
    const bool given = !final_edge_.empty() && final_edge_row_ == next_;
    if (!given) sync_chunker();
    const auto& layout = layout_;
    if (given && final_edge_.size() != layout.size()) throw std::logic_error("edge chunks: one per array");
    const std::vector<EncodedChunk> edge = given ? std::move(final_edge_) : chunker().encode_open();
    std::vector<EncodedChunkRun> runs(edge.size());
    for (std::size_t a = 0; a < edge.size(); ++a) {
      const hsize_t R = layout[a].chunk_rows;  // the open chunk after next_ rows, as the chunker has it
      runs[a].first_chunk = next_ / R;
      if (edge[a].bytes.empty() != (next_ % R == 0)) throw std::logic_error("edge chunk of " + layout[a].name + " does not match its rows");
      if (next_ % R > 0) runs[a].chunks.push_back(edge[a]);
    }
    store(runs);
    // the coordinate, now that its size is known
    make_design_scale(next_);
    if (next_ > 0) h5::write_box<std::int64_t>(design_, {0}, {next_}, design_rows_.data());
    for (hid_t d : stacked_datasets())
      if (d >= 0) h5::attach(d, design_, 0);
  }

 private:
  // The byte address of the chunk at `offset` of `d`, just written as `c` (checked: its size and mask).
  static std::uint64_t chunk_address(hid_t d, const std::vector<hsize_t>& offset, const EncodedChunk& c) {
    unsigned mask = 0;
    haddr_t addr = HADDR_UNDEF;
    hsize_t size = 0;
    h5::check(H5Dget_chunk_info_by_coord(d, offset.data(), &mask, &addr, &size), "locate a trajectory chunk");
    if (addr == HADDR_UNDEF || size != c.bytes.size() || mask != c.filter_mask)
      throw std::logic_error("a trajectory chunk is not where HDF5 was asked to write it");
    return std::uint64_t(addr);
  }
  // The `design` coordinate of `K` steps: a fixed size, so that readers see a fixed dimension.
  void make_design_scale(hsize_t K) {
    const hsize_t chunk_k = std::max<hsize_t>(1, std::min<hsize_t>(K, 4096));
    design_ = h5::create_dataset<std::int64_t>(group_, "design", {K}, {chunk_k});
    h5::describe(design_, "1", "index of the stored design in the sweep (C order over the coordinates)");
    h5::set_scale(design_, "design");
  }
  // Dimension 0 of `d` is `design` (direct arrays: attached by finish(), once it exists).
  void attach_design(hid_t d) {
    if (!direct_) h5::attach(d, design_, 0);
  }
  // Every direct array to `rows` designs (their chunks at offsets below it can then be written).
  void grow(hsize_t rows) {
    for (hid_t d : stacked_datasets()) {
      if (d < 0) continue;
      std::vector<hsize_t> shape = h5::shape(d);
      if (shape.empty() || shape[0] >= rows) continue;
      shape[0] = rows;
      h5::check(H5Dset_extent(d, shape.data()), "extend a trajectory array to " + std::to_string(rows) + " steps");
    }
  }

  // After encoded steps the chunker continues at their end, which must close every chunk
  // (encoded steps do not carry their open rows: the edges come with the last of them).
  void sync_chunker() {
    if (chunker_synced_) return;
    if (chunker().rows_open_at(next_) > 0)
      throw std::logic_error("rows after encoded steps whose open rows were not given");
    chunker().restore_rows(next_, StackedRows{next_, 0, std::vector<const void*>(layout_.size(), nullptr)});
    chunker_synced_ = true;
  }

  SweepMeta meta_;
  ChunkCodec codec_;
  std::vector<StackedArray> layout_;  // direct: the stacked arrays
  std::unique_ptr<StackedChunker> chunker_;  // direct: made by chunker() when first needed
  StackedChunker& chunker() {
    if (!chunker_) chunker_ = std::make_unique<StackedChunker>(layout_, codec_);
    return *chunker_;
  }
  EncodeRunner runner_ = serial_encode_runner();
  bool chunker_synced_ = true;
  std::vector<EncodedChunk> final_edge_;  // EncodedSteps::edge of the last append_encoded
  hsize_t final_edge_row_ = 0;            // rows stored when it came
  std::optional<hsize_t> K_;          // the steps announced (nullopt: a final file's, not known)
  hsize_t next_ = 0;
  bool direct_ = false;
  std::vector<std::int64_t> design_rows_;  // direct: the design index of every step so far (as stored)
  int ns_ = 0;
  std::vector<hsize_t> grid_;
  Handle group_, design_, speed_, design_values_, derived_values_, grid_index_;
  StepScales scales_;
  std::vector<Handle> arrays_;
};

}  // namespace pw::sweep_io
