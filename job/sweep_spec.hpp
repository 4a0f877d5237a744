// pipewalker/job/sweep_spec.hpp — what a [sweep] varies: a grid (axes, optionally with one group
// of zipped axes), a sampled set (sampling with bounded axes) or a list of points.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/words.hpp"
#include "job/distribution.hpp"

namespace pw {

// One sweep axis over a numeric parameter key (core/parameters.hpp): the resolved grid values,
// from explicit values or a range from..to (inclusive, robust to rounding) by step.
struct SweepAxis {
  std::string key;             // e.g. "gait.s", "gait.x2", "gait.x2[2]"
  std::vector<double> values;  // in order
};

// A sampled parameter: a sampled sweep axis, a sensitivity or an uncertainty parameter, with its
// distribution (job/distribution.hpp; uniform on [lower, upper] unless given).
struct BoundedParameter {
  std::string key;              // numeric parameter key (core/parameters.hpp), e.g. "gait.s"
  double lower = 0, upper = 0;  // where its values lie: lower < upper; an uncut normal's are -inf, inf,
                                // an uncut lognormal's 0, inf; finite ends are allowed values of the key
  Distribution distribution;
};

enum class SamplingMethod { Sobol, Lhs, Random };
PW_ENUM_WORDS(SamplingMethod, "sobol", "lhs", "random");
enum class SobolScramble { None, Shift };
PW_ENUM_WORDS(SobolScramble, "none", "shift");

// The largest sampled set (and point list) a sweep takes.
inline constexpr std::uint64_t kMaxSampledPoints = 100'000'000;

// [sweep] sampling = { method, n, seed, scramble } with axes { key, lower, upper }.
struct SamplingSpec {
  SamplingMethod method = SamplingMethod::Sobol;
  std::uint64_t n = 0;  // points, >= 2
  std::uint64_t seed = 0;
  SobolScramble scramble = SobolScramble::Shift;  // sobol only
};

// [sweep] points: a CSV file (header naming keys, one design per row) or an inline list.
struct PointList {
  std::string source;             // the CSV path as written in the job, or "inline"
  std::string resolved_path;      // the CSV path relative to the working directory; empty inline
  std::vector<std::string> keys;  // one per column
  std::vector<double> values;     // row-major, shape (n, keys.size())
  std::size_t size() const { return keys.empty() ? 0 : values.size() / keys.size(); }
};

// A sweep is one of: a grid (axes, optionally with one group of zipped axes that vary together
// as one more grid dimension after the axes); a sampled set (sampling with bounded axes); or a
// list of points. The job parser checks they fit together.
struct SweepSpec {
  std::vector<SweepAxis> axes;            // Cartesian product in this order; last axis varies fastest
  std::vector<SweepAxis> zip;             // equal lengths; design k of the zip takes value k of each
  std::vector<BoundedParameter> bounded;  // sampled axes { key, lower, upper }
  std::optional<SamplingSpec> sampling;
  std::optional<PointList> points;
  std::string sampling_where, points_where, zip_where, bounded_where;  // "FILE:LINE:COL: KEY", for messages
  bool present() const { return !axes.empty() || !zip.empty() || sampling.has_value() || points.has_value(); }
  bool is_grid() const { return !sampling && !points; }
};

}  // namespace pw
