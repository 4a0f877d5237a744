// pipewalker/io/sweep_meta.cpp — what every sweep file records: the root attributes, the
// coordinates, the part and the error of a damaged file.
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

DamagedFile::DamagedFile(const std::string& path, const std::string& why)
    : InputError("'" + path + "' is damaged: " + why), path_(path) {}

std::string fingerprint_hex(std::uint64_t f) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(f));
  return buf;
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

bool is_index_coordinate(std::string_view key) { return key == "design" || key == "zip"; }

namespace sweep_io {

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
  scenario_attributes(root, m);
}

void timing_attributes(hid_t root, const SweepTiming& t) {
  h5::set_attr<std::int32_t>(root, "threads", t.threads);
  h5::set_attr<double>(root, "run_seconds", t.run_seconds);
  h5::set_attr<double>(root, "compute_seconds", t.compute_seconds);
  h5::set_attr<double>(root, "write_seconds", t.write_seconds);
  h5::set_attr<double>(root, "designs_per_second", t.designs_per_second);
}

SweepMeta read_meta(hid_t f, SweepPart& part, bool partial) {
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
  read_scenario_attributes(f, m);
  const auto p = SweepPart::parse(need_s("shard"));
  if (!p) throw std::runtime_error("root attribute 'shard' is not \"whole\" or K/N");
  part = *p;
  std::uint64_t n = 1;
  // A partial file records only its coordinates' lengths: their values are the job's (its
  // fingerprint), and a chunk file's cost stays O(1) in the size of the design set.
  if (const auto lengths = partial ? h5::get_attr_string(f, "dimension_lengths") : std::nullopt) {
    const std::vector<std::string> keys = split_lines(need_s("axes")), lens = split_lines(*lengths);
    if (keys.empty() || keys.size() != lens.size()) throw std::runtime_error("dimension_lengths do not match axes");
    for (std::size_t k = 0; k < keys.size(); ++k) {
      if (lens[k].empty() || lens[k].size() > 19 || lens[k].find_first_not_of("0123456789") != std::string::npos)
        throw std::runtime_error("dimension_lengths: '" + lens[k] + "' is not a length");
      const std::uint64_t len = std::stoull(lens[k]);
      if (len == 0 || n > m.n_designs / len) throw std::runtime_error("the coordinates do not span n_designs");
      n *= len;
      m.axes.push_back({keys[k], {}});  // no values in a partial file
    }
    if (n != m.n_designs) throw std::runtime_error("the coordinates do not span n_designs");
    if (m.chunk_size == 0 || m.n_chunks != (m.n_designs + m.chunk_size - 1) / m.chunk_size)
      throw std::runtime_error("chunk_size and n_chunks disagree with n_designs");
    return m;
  }
  int implicit = -1;  // a partial file's index coordinate (design or zip): not stored, its length implied
  for (const auto& key : split_lines(need_s("axes"))) {
    // (a partial file's own `design` dataset is its rows' index; a `zip` of older files is read)
    if (partial && is_index_coordinate(key) && (key == "design" || !h5::exists(f, key))) {
      if (implicit >= 0) throw std::runtime_error("two index coordinates");
      implicit = int(m.axes.size());
      m.axes.push_back({key, {}});  // no values: a partial file's rows carry their design index
      continue;
    }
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
  if (implicit >= 0) {  // its length: what the other coordinates leave of n_designs
    if (n == 0 || m.n_designs % n != 0) throw std::runtime_error("the coordinates do not span n_designs");
    n = m.n_designs;
  }
  if (n != m.n_designs) throw std::runtime_error("the coordinates do not span n_designs");
  if (m.chunk_size == 0 || m.n_chunks != (m.n_designs + m.chunk_size - 1) / m.chunk_size)
    throw std::runtime_error("chunk_size and n_chunks disagree with n_designs");
  return m;
}

// Entries of a coordinate (variable) written at a time: 64 Ki, so a generated set's stay O(1).
constexpr std::uint64_t kBlock = std::uint64_t{1} << 16;

std::vector<Handle> write_axis_scales(hid_t loc, const SweepMeta& m, bool partial) {
  std::vector<Handle> scales;
  if (partial) {  // the lengths only (read_meta): O(1) per chunk file whatever the design set
    std::vector<std::string> lens;
    for (const auto& a : m.axes) lens.push_back(std::to_string(a.size()));
    h5::set_attr(loc, "dimension_lengths", join_lines(lens));
    return scales;
  }
  for (const auto& a : m.axes) {
    if (is_index_coordinate(a.key)) {
      if (partial) continue;  // a partial file's rows carry their design index: O(1) per chunk file
      // Written block by block (a generated set's has no values: 0 .. length-1).
      Handle ds = h5::create_dataset<std::int64_t>(loc, a.key, {hsize_t(a.size())});
      std::vector<std::int64_t> idx;
      for (std::uint64_t b = 0; b < a.size(); b += kBlock) {
        idx.resize(std::size_t(std::min<std::uint64_t>(kBlock, a.size() - b)));
        for (std::size_t r = 0; r < idx.size(); ++r)
          idx[r] = a.values.empty() ? std::int64_t(b + r) : std::int64_t(a.values[b + r]);
        h5::write_box<std::int64_t>(ds, {hsize_t(b)}, {hsize_t(idx.size())}, idx.data());
      }
      h5::describe(ds, "1",
                   a.key == "design" ? "index of the design (rows of the sampled set or point list)"
                                     : "index along the zipped axes (entry k of every zipped key)");
      h5::set_scale(ds, a.key);
      scales.push_back(std::move(ds));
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
    if (k == m.axes.size() || m.axes[k].size() != v.size())
      throw std::logic_error("coordinate variable " + v.key + " is not over a coordinate of the sweep");
    const ParameterSpec* p = find_parameter(v.key);
    Handle d;
    if (v.fill) {  // a generated set's: block by block, O(block) memory
      d = h5::create_dataset<double>(loc, v.key, {hsize_t(v.size())});
      std::vector<double> block;
      for (std::uint64_t b = 0; b < v.size(); b += kBlock) {
        block.resize(std::size_t(std::min<std::uint64_t>(kBlock, v.size() - b)));
        v.fill(b, block);
        h5::write_box<double>(d, {hsize_t(b)}, {hsize_t(block.size())}, block.data());
      }
      h5::describe(d, p ? p->unit : "1", p ? p->description : std::string_view(v.key));
    } else {
      d = h5::write_dataset<double>(loc, v.key, {hsize_t(v.values.size())}, v.values.data(), p ? p->unit : "1",
                                    p ? p->description : std::string_view(v.key));
    }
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

}  // namespace sweep_io
}  // namespace pw
