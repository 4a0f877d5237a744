// pipewalker/io/sweep_file.cpp — the final sweep file: writing it, reading it back verified,
// and the version attributes any pipewalker file records.
#include "io/sweep_file.hpp"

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
#include "io/file_verify.hpp"
#include "io/steps_writer.hpp"
#include "io/sweep_file_parts.hpp"

namespace pw {

using namespace sweep_io;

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
    const JobFingerprint fp{meta.fingerprint, meta.resolved};
    write_common_attributes(file, "sweep", job, meta.instruction_set, meta.resolved.empty() ? nullptr : &fp);
    meta_attributes(file, meta, SweepPart{});
    impl_->shape = grid_shape(meta);
    std::vector<Handle> scales = write_axis_scales(file, meta);
    const Handle scenario_scale = write_scenario_scale(file, meta);
    impl_->fields.create(file, impl_->shape, meta.n_scenarios);
    std::vector<hid_t> ids;
    for (const auto& s : scales) ids.push_back(s);
    impl_->fields.attach(ids, scenario_scale.valid() ? hid_t(scenario_scale) : H5I_INVALID_HID);
    const std::string cv = coordinate_variables(meta);
    if (!cv.empty())
      for (const auto& d : impl_->fields.ds) h5::set_attr(d, "coordinates", cv);
    if (impl_->fields.scenario.valid()) {  // CF: the scenario keys are coordinates of every scenario's V_exact
      std::string sv = cv;
      for (const auto& v : meta.scenario_variables) sv += (sv.empty() ? "" : " ") + v.key;
      h5::set_attr(impl_->fields.scenario, "coordinates", sv);
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}

SweepFileWriter::~SweepFileWriter() { delete impl_; }

void SweepFileWriter::write(std::uint64_t begin, const SweepColumns& columns) {
  impl_->fields.write(impl_->shape, begin, columns);
}

void SweepFileWriter::begin_steps(std::optional<std::uint64_t> count) {
  const auto& m = impl_->meta;
  impl_->steps = std::make_unique<StepsWriter>(
      impl_->file, count, m.n_samples, impl_->shape, axis_keys(m),
      m.trajectories == "best" ? "steps at speed V of the designs of highest V (V descending)"
                               : "steps at speed V of every design with a step (V > 0)",
      true, &m);
  if (impl_->runner) impl_->steps->set_runner(impl_->runner);
}

std::vector<std::vector<std::uint64_t>> SweepFileWriter::write_encoded_steps(const EncodedSteps& steps) {
  if (!impl_->steps) throw std::logic_error("write_encoded_steps before begin_steps");
  return impl_->steps->append_encoded(steps);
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
    // Every chunk of every dataset against its checksum first (/trajectories, /sensitivity, ...):
    // nothing of a damaged file is used, whatever part of it the caller reads.
    verify_every_chunk(*f);
    meta = read_meta(*f, c.part);
    c.axes = meta.axes;
    c.instruction_set = meta.instruction_set;
    FieldSet fs;
    fs.open(*f, meta.n_scenarios);
    c.scenarios = read_scenario_variables(*f, meta);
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

std::vector<std::string> SweepFileContents::varied_keys() const {
  std::vector<std::string> keys;
  for (const auto& a : axes)
    if (!is_index_coordinate(a.key)) keys.push_back(a.key);
  for (const auto& v : variables) keys.push_back(v.key);
  return keys;
}

std::vector<double> SweepFileContents::varied_values(std::uint64_t i) const {
  std::vector<std::uint64_t> at(axes.size());  // design i's index along each dimension, C order
  for (std::size_t a = axes.size(); a-- > 0;) {
    at[a] = i % axes[a].values.size();
    i /= axes[a].values.size();
  }
  std::vector<double> out;
  for (std::size_t a = 0; a < axes.size(); ++a)
    if (!is_index_coordinate(axes[a].key)) out.push_back(axes[a].values[at[a]]);
  for (const auto& v : variables)
    for (std::size_t a = 0; a < axes.size(); ++a)
      if (axes[a].key == v.over) out.push_back(v.values[at[a]]);
  return out;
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