// pipewalker/io/uncertainty_file.hpp — the /uncertainty group of a `pipewalker uncertainty` file
// (layout in io/HDF5_LAYOUT.md): the estimates with their intervals over three small
// coordinates (statistic, quantile, threshold) and, per parameter, its distribution and how the
// designs that cannot walk differ in it. Writers only write: the caller hands over every value
// (sweep/uncertainty_table.cpp). Also the study a sweep-like file holds (its design_set).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/study_header.hpp"

namespace pw {

struct UncertaintyTable : StudyHeader {  // method, output, sample, distributions, notes (io/study_header.hpp)
  std::string output_description;
  std::uint64_t walking = 0;
  std::vector<std::string> statistic;  // (statistic) "P_walk", "mean", "std"
  std::vector<double> statistic_value, statistic_lower, statistic_upper;  // (statistic)
  std::vector<double> quantile, quantile_value, quantile_lower, quantile_upper;  // (quantile): levels, values
  std::vector<double> threshold, exceedance, exceedance_lower, exceedance_upper;  // (threshold)
  std::vector<std::string> keys, units;  // (parameter) key, its unit
  // (parameter) designs that cannot walk against those that do: KS distance of the input, the
  // distance a real difference exceeds, the 5-95 % range of their values, the share of all
  // designs in it, their median unit coordinate; NaN when every design walks or none does.
  std::vector<double> failing_ks, failing_critical, failing_lower, failing_upper, failing_share, failing_median_unit;
};

// Creates group "uncertainty" in `loc` and writes the table. Throws std::runtime_error.
void write_uncertainty_group(hid_t loc, const UncertaintyTable& table);
// Reads it back; throws InputError if `path` has no complete /uncertainty group.
UncertaintyTable read_uncertainty_group(const std::string& path);

// The root attribute `design_set` of a sweep-like file ("sampling", "sensitivity",
// "uncertainty", ...), nullopt when it has none (a grid) or cannot be read.
std::optional<std::string> read_design_set(const std::string& path);

}  // namespace pw
