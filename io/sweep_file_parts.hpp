// pipewalker/io/sweep_file_parts.hpp — internals shared by the sweep-file sources (not an API):
// the root attributes every sweep file carries, its coordinates, the per-design datasets from
// PW_DESIGN_FIELDS (FieldSet), and the pieces of /trajectories (io/steps_writer.hpp writes it).
#pragma once

#include <string>
#include <vector>

#include "io/file_attributes.hpp"
#include "io/hdf5.hpp"
#include "io/hdf5_chunk_codec.hpp"
#include "io/sweep_meta.hpp"

namespace pw::sweep_io {

using h5::Handle;

inline std::vector<std::string> axis_keys(const SweepMeta& m) {
  std::vector<std::string> keys;
  for (const auto& a : m.axes) keys.push_back(a.key);
  return keys;
}

inline std::vector<hsize_t> grid_shape(const SweepMeta& m) {
  std::vector<hsize_t> s;
  for (const auto& a : m.axes) s.push_back(a.size());
  return s;
}

// Root attributes every sweep file shares.
void meta_attributes(hid_t root, const SweepMeta& m, const SweepPart& part);
void timing_attributes(hid_t root, const SweepTiming& t);
// Reads meta attributes; throws std::runtime_error("...") naming what is missing. `partial`: a
// chunk or shard file, whose index coordinate (design, zip) is not stored: its axis comes back
// without values (only final files hold them).
SweepMeta read_meta(hid_t f, SweepPart& part, bool partial = false);
// Axis coordinates as dimension scales; returns their handles in order. Partial files store only
// the coordinates' lengths (root attribute dimension_lengths; their own `design` is the rows'
// index). Final files also get the coordinate
// variables, attached to their index coordinate (CF: listed in each field's `coordinates`).
std::vector<Handle> write_axis_scales(hid_t loc, const SweepMeta& m, bool partial = false);
// CF `coordinates` of the per-design fields: the coordinate variables' keys.
std::string coordinate_variables(const SweepMeta& m);
// [scenarios] (io/scenario_scales.cpp): the root attributes `scenarios` (the count) and
// `scenario_keys` (newline-separated) when there are scenarios, and reading them back.
void scenario_attributes(hid_t root, const SweepMeta& m);
void read_scenario_attributes(hid_t root, SweepMeta& m);
// A final file's coordinate `scenario` (int64 0..k-1, a dimension scale) and each scenario key
// over it; an invalid handle without scenarios.
Handle write_scenario_scale(hid_t loc, const SweepMeta& m);
// The scenario keys' values read back from a final file (their datasets over `scenario`).
std::vector<CoordinateVariable> read_scenario_variables(hid_t f, const SweepMeta& m);

// ---- the per-design datasets, from PW_DESIGN_FIELDS -------------------------------------------

struct FieldSet {
  std::vector<Handle> ds;  // in table order
  Handle scenario;         // V_exact_scenario (dims..., scenario), with [scenarios] only

  // dims: the design set's shape (final file) or one flat dimension (partial files); with
  // `scenarios` > 0 also V_exact_scenario over dims and the scenarios. `whole`: each dataset one
  // uncompressed chunk, written at once by write_whole (chunk files: read once by the same run,
  // their bytes not worth compressing).
  void create(hid_t loc, const std::vector<hsize_t>& dims, std::uint64_t scenarios = 0, bool whole = false) {
    ds.clear();
    scenario.reset();
    if (scenarios > 0) {
      std::vector<hsize_t> sd = dims;
      sd.push_back(hsize_t(scenarios));
      scenario = h5::create_dataset<double>(loc, std::string(kScenarioFieldName), sd, whole ? sd : std::vector<hsize_t>{});
      h5::describe(scenario, "m/s", kScenarioFieldLongName);
    }
#define PW_X(name, type, units, long_name, flags, domain)                                                      \
  {                                                                                                           \
    Handle d = create_field<type>(loc, #name, dims, !whole, whole ? dims : std::vector<hsize_t>{}); /* io/file_attributes.hpp */ \
    ds.push_back(std::move(d));                                                                               \
  }
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
  }
  // Every row at once into datasets made `whole`: each one chunk, its Fletcher-32 computed here
  // and its bytes stored as they are (H5Dwrite_chunk: no chunk cache, no copy through HDF5).
  void write_whole(const SweepColumns& c) {
    ChunkCodec codec;
    codec.shuffle = false;
    codec.compression = ChunkCompression::None;
    ChunkScratch scratch;
    EncodedChunk e;
    auto put = [&](hid_t d, const void* data, std::size_t n, std::size_t element_size, std::size_t rank) {
      codec.element_size = element_size;
      encode_chunk(codec, {static_cast<const std::uint8_t*>(data), n * element_size}, e, scratch);
      const std::vector<hsize_t> origin(rank, 0);
      write_encoded_chunk(d, origin, e);
    };
    std::size_t i = 0;
#define PW_X(name, type, ...) put(ds[i++], c.name.data(), c.name.size(), sizeof(type), 1);
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
    if (!scenario.valid()) return;
    if (c.scenarios != scenarios()) throw std::logic_error("results of " + std::to_string(c.scenarios) + " scenarios for a file of " + std::to_string(scenarios()));
    put(scenario, c.V_exact_scenario.data(), c.V_exact_scenario.size(), sizeof(double), 2);
  }
  // `scenarios`: the count the file's root attribute `scenarios` says (0: none).
  void open(hid_t loc, std::uint64_t scenarios = 0) {
    ds.clear();
    for (const auto& f : design_fields()) ds.push_back(h5::open_dataset(loc, std::string(f.name)));
    scenario.reset();
    if (scenarios > 0) {
      scenario = h5::open_dataset(loc, std::string(kScenarioFieldName));
      const auto sh = h5::shape(scenario);
      if (sh.empty() || sh.back() != scenarios)
        throw std::runtime_error(std::string(kScenarioFieldName) + " is not over the " + std::to_string(scenarios) + " scenarios");
    }
  }
  // The scales of the per-design dimensions, and of `scenario` (V_exact_scenario's last; none: -1).
  void attach(const std::vector<hid_t>& scales, hid_t scenario_scale = H5I_INVALID_HID) {
    for (const auto& d : ds)
      for (std::size_t k = 0; k < scales.size(); ++k) h5::attach(d, scales[k], unsigned(k));
    if (!scenario.valid()) return;
    for (std::size_t k = 0; k < scales.size(); ++k) h5::attach(scenario, scales[k], unsigned(k));
    if (scenario_scale >= 0) h5::attach(scenario, scenario_scale, unsigned(scales.size()));
  }
  std::uint64_t scenarios() const { return scenario.valid() ? h5::shape(scenario).back() : 0; }
  void write(const std::vector<hsize_t>& shape, hsize_t begin, const SweepColumns& c) {
    std::size_t i = 0;
#define PW_X(name, type, ...) h5::write_linear<type>(ds[i++], shape, begin, c.size(), c.name.data());
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
    if (!scenario.valid()) return;
    const hsize_t k = scenarios();
    if (c.scenarios != k) throw std::logic_error("results of " + std::to_string(c.scenarios) + " scenarios for a file of " + std::to_string(k));
    std::vector<hsize_t> sd = shape;
    sd.push_back(k);
    h5::write_linear<double>(scenario, sd, begin * k, c.size() * k, c.V_exact_scenario.data());
  }
  void read(const std::vector<hsize_t>& shape, hsize_t begin, hsize_t n, SweepColumns& c) {
    c.scenarios = std::size_t(scenarios());
    c.resize(std::size_t(n));
    std::size_t i = 0;
#define PW_X(name, type, ...) h5::read_linear<type>(ds[i++], shape, begin, n, c.name.data());
    PW_DESIGN_FIELDS(PW_X)
#undef PW_X
    if (!scenario.valid()) return;
    const hsize_t k = c.scenarios;
    std::vector<hsize_t> sd = shape;
    sd.push_back(k);
    h5::read_linear<double>(scenario, sd, begin * k, n * k, c.V_exact_scenario.data());
  }
  void check_length(hsize_t n) const {
    for (const auto& d : ds) {
      hsize_t len = 1;
      for (auto x : h5::shape(d)) len *= x;
      if (len != n) throw std::runtime_error("a per-design dataset has " + std::to_string(len) + " values, expected " + std::to_string(n));
    }
    if (scenario.valid()) {
      hsize_t len = 1;
      for (auto x : h5::shape(scenario)) len *= x;
      if (len != n * scenarios()) throw std::runtime_error(std::string(kScenarioFieldName) + " has the wrong length");
    }
  }
};

// A dataset whose chunks are written encoded (direct chunk write): chunked over `chunk_rows`
// whole designs, with `codec`'s pipeline (checked), of file type `type`.
Handle create_direct_dataset(hid_t loc, const std::string& name, hid_t type, const std::vector<hsize_t>& dims,
                             std::uint64_t chunk_rows, const ChunkCodec& codec);
// A partial file's step arrays (PW_STEP_ARRAYS order) as stacked arrays: one design per chunk,
// in the stored types (float64, uint8 for supporting).
std::vector<StackedArray> partial_step_arrays(int n_samples);
// Reads steps [i0, i0 + k) of a /trajectories group (without `step_arrays`: all but the step
// arrays).
void read_steps_rows(hid_t g, hsize_t i0, hsize_t k, int n_samples, StackedSteps& out, bool step_arrays = true);
// The `design` index of a /trajectories group (empty without the group).
std::vector<std::int64_t> read_step_index(hid_t file);

}  // namespace pw::sweep_io
