// pipewalker/io/scenario_scales.cpp — what a sweep file records of the job's [scenarios]: the
// root attributes, and in a final file the coordinate `scenario` with each scenario key over it
// (io/HDF5_LAYOUT.md, "Scenarios"); see io/sweep_file_parts.hpp.
#include <numeric>
#include <stdexcept>

#include "core/parameters.hpp"
#include "io/sweep_file_parts.hpp"

namespace pw::sweep_io {

void scenario_attributes(hid_t root, const SweepMeta& m) {
  if (m.n_scenarios == 0) return;
  h5::set_attr<std::uint64_t>(root, "scenarios", m.n_scenarios);
  std::vector<std::string> keys;
  for (const auto& v : m.scenario_variables) keys.push_back(v.key);
  h5::set_attr(root, "scenario_keys", join_lines(keys));
}

void read_scenario_attributes(hid_t root, SweepMeta& m) {
  m.n_scenarios = h5::get_attr<std::uint64_t>(root, "scenarios").value_or(0);
  m.scenario_variables.clear();
  if (m.n_scenarios == 0) return;
  for (const auto& key : split_lines(h5::get_attr_string(root, "scenario_keys").value_or("")))
    m.scenario_variables.push_back({key, "scenario", {}});
  if (m.scenario_variables.empty()) throw std::runtime_error("root attribute 'scenario_keys' is missing");
}

Handle write_scenario_scale(hid_t loc, const SweepMeta& m) {
  if (m.n_scenarios == 0) return Handle();
  std::vector<std::int64_t> index(m.n_scenarios);
  std::iota(index.begin(), index.end(), std::int64_t{0});
  Handle scale = h5::write_coordinate<std::int64_t>(loc, "scenario", index, "1",
                                                    "index of the scenario ([scenarios]: C order over its axes, or its points' rows)");
  for (const auto& v : m.scenario_variables) {
    if (v.values.size() != m.n_scenarios) throw std::logic_error("scenario key " + v.key + " is not over the scenarios");
    const ParameterSpec* p = find_parameter(v.key);
    Handle d = h5::write_dataset<double>(loc, v.key, {hsize_t(v.values.size())}, v.values.data(), p ? p->unit : "1",
                                         p ? p->description : std::string_view(v.key));
    h5::attach(d, scale, 0);
  }
  return scale;
}

std::vector<CoordinateVariable> read_scenario_variables(hid_t f, const SweepMeta& m) {
  std::vector<CoordinateVariable> out;
  if (m.n_scenarios == 0) return out;
  const auto index = h5::read_all<std::int64_t>(f, "scenario");
  if (index.size() != m.n_scenarios) throw std::runtime_error("coordinate scenario does not hold the scenarios");
  for (std::size_t j = 0; j < index.size(); ++j)
    if (index[j] != std::int64_t(j)) throw std::runtime_error("coordinate scenario is not 0..n-1");
  for (const auto& v : m.scenario_variables) {
    CoordinateVariable c{v.key, "scenario", h5::read_all<double>(f, v.key)};
    if (c.values.size() != m.n_scenarios) throw std::runtime_error("scenario key " + v.key + " is not over the scenarios");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace pw::sweep_io
