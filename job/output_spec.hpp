// pipewalker/job/output_spec.hpp — [output]: where a study's file goes and what it stores.
#pragma once

#include <string>

#include "core/words.hpp"

namespace pw {

// Which steps a sweep stores.
enum class TrajectoryOutput { None, Best, All };
PW_ENUM_WORDS(TrajectoryOutput, "none", "best", "all");

// How stored trajectories are written: precision ("float64" default, "float32") and compression
// ("gzip" default: every HDF5 reader has it; "lz4": faster, needs the H5Z-LZ4 plugin to read,
// e.g. Debian's hdf5-filter-plugin or Python's hdf5plugin).
enum class TrajectoryPrecision { Float64, Float32 };
PW_ENUM_WORDS(TrajectoryPrecision, "float64", "float32");
enum class TrajectoryCompression { Gzip, Lz4 };
PW_ENUM_WORDS(TrajectoryCompression, "gzip", "lz4");

struct OutputSpec {
  std::string file;  // empty: default under results/ named after the job file
  TrajectoryOutput trajectories = TrajectoryOutput::None;
  int best = 10;  // K for trajectories = "best"
  TrajectoryPrecision precision = TrajectoryPrecision::Float64;
  TrajectoryCompression compression = TrajectoryCompression::Gzip;
};

}  // namespace pw
