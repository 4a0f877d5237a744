// pipewalker/io/job_keys.hpp — every key a job file (or --set) can name, with unit, default and
// description: `pipewalker keys` and the Python module's pw.keys() print this one table.
//
// Numeric design keys come from core/parameters.hpp (their defaults from core/design.hpp);
// the keys io/job.cpp handles itself (choices, [output], [optimize], sweep.axes) are listed in
// special_keys(); the study tables' keys ([sweep] sampling/points/zip, [sensitivity]) come from
// io/study_spec.cpp's table of them.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace pw {

// A key job.cpp parses itself (not a numeric parameter).
struct SpecialKey {
  std::string_view key;
  std::string_view unit;         // "" when the value is not a quantity
  std::string_view description;
};
std::span<const SpecialKey> special_keys();

struct JobKey {
  std::string key;            // e.g. "robot.l2", "gait.x2[1]", "solver.kappa", "output.best"
  std::string unit;           // SI unit, "1" dimensionless, "" not a quantity
  std::string default_value;  // in TOML syntax; "" when derived or none (see description)
  std::string description;    // one line, with what is allowed
  std::string table;          // "robot", "mass", ..., "sweep", "output", "optimize", "sensitivity", "" (title)
  bool numeric = false;       // a numeric parameter: may be a sweep axis or optimisation variable
};

// Every key in job-file order: the parameter table, then the special keys with the study
// tables' keys ([sweep] ones after sweep.axes, [sensitivity] last).
std::vector<JobKey> job_keys();

// The table as aligned text (what `pipewalker keys` prints).
std::string format_job_keys(const std::vector<JobKey>& keys);

}  // namespace pw
