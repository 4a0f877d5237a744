// pipewalker/io/study_spec.hpp — study designs beyond the grid, as read from a job file:
// [sweep] sampling / points / zip, and the [sensitivity] table.
//
// The words of every enum here live in this file's ToString/StringTo pairs and nowhere else
// (job parsing, HDF5 attributes, JSON and the CLI all go through them).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pw {

// ---- enum words ------------------------------------------------------------------------------

enum class SamplingMethod { Sobol, Lhs, Random };
enum class SobolScramble { None, Shift };
enum class SensitivityMethod { Sobol, Morris };
// What a sensitivity study analyses: V with designs that cannot walk (infeasible, at rest)
// counted as V = 0; V over feasible designs only; or the 0/1 indicator of a walking design.
enum class SensitivityOutput { V, VFeasible, Feasible };

std::string_view ToString(SamplingMethod m);
std::string_view ToString(SobolScramble s);
std::string_view ToString(SensitivityMethod m);
std::string_view ToString(SensitivityOutput o);
// nullopt for a word that is not one of the enum's.
std::optional<SamplingMethod> StringToSamplingMethod(std::string_view s);
std::optional<SobolScramble> StringToSobolScramble(std::string_view s);
std::optional<SensitivityMethod> StringToSensitivityMethod(std::string_view s);
std::optional<SensitivityOutput> StringToSensitivityOutput(std::string_view s);
// Every word of an enum, in declaration order (for "expected one of ..." messages).
std::span<const std::string_view> SamplingMethodWords();
std::span<const std::string_view> SobolScrambleWords();
std::span<const std::string_view> SensitivityMethodWords();
std::span<const std::string_view> SensitivityOutputWords();

// ---- specs -----------------------------------------------------------------------------------

// A parameter with bounds: a sampled sweep axis or a sensitivity parameter.
struct BoundedParameter {
  std::string key;       // numeric parameter key (core/parameters.hpp), e.g. "gait.s"
  double lower = 0, upper = 0;  // lower < upper, both allowed values of the key
};

// [sweep] sampling = { method, n, seed, scramble } with axes { key, lower, upper }.
struct SamplingSpec {
  SamplingMethod method = SamplingMethod::Sobol;
  std::uint64_t n = 0;     // points, >= 2
  std::uint64_t seed = 0;
  SobolScramble scramble = SobolScramble::Shift;  // sobol only
};

// [sweep] points: a CSV file (header naming keys, one design per row) or an inline list.
struct PointList {
  std::string source;                 // the CSV path as written in the job, or "inline"
  std::string resolved_path;          // the CSV path relative to the working directory; empty inline
  std::vector<std::string> keys;      // one per column
  std::vector<double> values;         // row-major, shape (n, keys.size())
  std::size_t size() const { return keys.empty() ? 0 : values.size() / keys.size(); }
};

// [sensitivity]
struct SensitivitySpec {
  bool present = false;
  SensitivityMethod method = SensitivityMethod::Sobol;
  std::uint64_t n = 1024;       // sobol: base samples N (N (d + 2) evaluations); morris: trajectories r (r (d + 1))
  std::uint64_t seed = 0;
  int bootstrap = 1000;         // resamples for the confidence intervals (0: none)
  double confidence = 0.95;     // level of the intervals
  int levels = 4;               // morris: grid levels p (even, >= 2)
  SobolScramble scramble = SobolScramble::Shift;
  SensitivityOutput output = SensitivityOutput::V;
  std::vector<BoundedParameter> parameters;
  std::string parameters_where;  // "FILE:LINE:COL: sensitivity.parameters", for messages
};

// Reads a points CSV: first non-comment line the header (keys), then one row of numbers per
// design; blank lines and lines starting with '#' are skipped; fields are separated by commas
// (spaces around them ignored). Checks each key is a numeric parameter appearing once and
// each value a finite number the key allows. `path` is opened as given; messages name
// `path:LINE` and the key. Throws InputError.
PointList read_points_csv(const std::string& path);
// The same from text (`path` for messages only).
PointList parse_points_csv(const std::string& text, const std::string& path);

}  // namespace pw
