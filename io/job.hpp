// pipewalker/io/job.hpp — a job file: a design description plus study settings.
//
// A job is a TOML file (toml++). Design keys (robot.*, mass.*, pipe.*, gait.*, env.*, drives.*,
// solver.*) default to the paper's values with the corrections of
// docs/MODEL.md#corrections-to-the-printed-paper, so a job holds only what
// differs. Study tables: [sweep] (axes), [output] (file, trajectories), [optimize].
// Every problem in a job is reported as pw::InputError naming the file and line or the key,
// and what was expected; the CLI turns it into exit code 2.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "core/design.hpp"
#include "io/study_spec.hpp"

namespace pw {

// Bad input: message already names the file/line or key and what was expected.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One sweep axis over a numeric parameter key (core/parameters.hpp): explicit values, or a
// range from..to (inclusive, robust to rounding) by step.
struct SweepAxis {
  std::string key;            // e.g. "gait.s", "gait.x2", "gait.x2[2]"
  std::vector<double> values; // the resolved grid values, in order
};

// A sweep is one of: a grid (axes, optionally with one group of zipped axes that vary together
// as one more grid dimension after the axes); a sampled set (sampling with bounded axes); or a
// list of points. io/study_spec.hpp has the parts; job parsing checks they fit together.
struct SweepSpec {
  std::vector<SweepAxis> axes;  // Cartesian product in this order; last axis varies fastest
  std::vector<SweepAxis> zip;   // equal lengths; design k of the zip takes value k of each
  std::vector<BoundedParameter> bounded;  // sampled axes { key, lower, upper }
  std::optional<SamplingSpec> sampling;
  std::optional<PointList> points;
  std::string sampling_where, points_where, zip_where, bounded_where;  // "FILE:LINE:COL: KEY", for messages
  bool present() const { return !axes.empty() || !zip.empty() || sampling.has_value() || points.has_value(); }
  bool is_grid() const { return !sampling && !points; }
};

enum class TrajectoryOutput { None, Best, All };
inline constexpr std::array<std::string_view, 3> kTrajectoryOutputWords{"none", "best", "all"};  // by value: the one spelling
inline const char* trajectory_output_name(TrajectoryOutput t) { return kTrajectoryOutputWords[std::size_t(t)].data(); }

// How stored trajectories are written: [output] precision ("float64" default, "float32") and
// compression ("gzip" default: every HDF5 reader has it; "lz4": faster, needs the H5Z-LZ4 plugin
// to read, e.g. Debian's hdf5-filter-plugin or Python's hdf5plugin). The words live here only.
enum class TrajectoryPrecision { Float64, Float32 };
enum class TrajectoryCompression { Gzip, Lz4 };
inline constexpr std::array<std::string_view, 2> kPrecisionWords{"float64", "float32"};
inline constexpr std::array<std::string_view, 2> kCompressionWords{"gzip", "lz4"};
// (The words are literals: .data() is NUL-terminated.)
inline const char* precision_name(TrajectoryPrecision p) { return kPrecisionWords[std::size_t(p)].data(); }
inline const char* compression_name(TrajectoryCompression c) { return kCompressionWords[std::size_t(c)].data(); }

struct OutputSpec {
  std::string file;  // empty: default under results/ named after the job file
  TrajectoryOutput trajectories = TrajectoryOutput::None;
  int best = 10;     // K for trajectories = "best"
  TrajectoryPrecision precision = TrajectoryPrecision::Float64;
  TrajectoryCompression compression = TrajectoryCompression::Gzip;
};

struct OptimizeVariable {
  std::string key;
  double lower, upper;
};

struct OptimizeSpec {
  bool present = false;
  std::string method = "cobyla";   // one of optim::kMethodWords (optim/method.hpp)
  std::vector<OptimizeVariable> variables;
  int best = 5;                     // starts: the best K designs of a sweep file (--from)
  std::vector<std::vector<double>> starts;  // or listed points, one value per variable
  double xtol_rel = 1e-6;
  double ftol_rel = 1e-9;
  int max_evaluations = 2000;
};

struct Job {
  std::string path;     // as given
  std::string text;     // the job file's full text (stored in outputs)
  std::vector<std::string> overrides;  // --set KEY=VALUE, in order (also stored)
  Design design;        // with overrides applied
  SweepSpec sweep;
  OutputSpec output;
  OptimizeSpec optimize;
  SensitivitySpec sensitivity;
};

// Reads and validates a job file, applying `overrides` ("KEY=VALUE", VALUE in TOML syntax) after
// the file. Throws InputError.
Job load_job(const std::string& path, const std::vector<std::string>& overrides = {});

// The same from text (path used in messages only).
Job parse_job(const std::string& text, const std::string& path,
              const std::vector<std::string>& overrides = {});

// Fingerprint of the resolved job (io/fingerprint.hpp: every value after defaults and --set,
// the study settings including a points CSV's designs, plus the file format and pipewalker
// versions), for resume and merge checks.
std::uint64_t job_fingerprint(const Job& job);

// For a sweep: refuses (InputError) a --set of a key that is one of the job's sweep axes, whose
// value every design takes from the axis instead.
void refuse_overrides_of_axes(const Job& job);

// Decimals of the shortest fixed-point text that reads back as x (0.13: 2, 0.005: 3, 2: 0),
// -1 if none up to 15. Range axes store from + k step rounded to max(decimals(from),
// decimals(step)) decimals, and `report` prints axis values by the same rule.
int range_decimals(double x);

}  // namespace pw
