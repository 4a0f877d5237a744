// pipewalker/job/keys.hpp — the key table (core/parameters.hpp's numeric parameters, then
// job/job_keys.hpp's rows) written out: the listing `pipewalker keys`, pw.keys() and docs/KEYS.md
// print, and a resolved job as TOML text.
#pragma once

#include <string>
#include <vector>

#include "job/job.hpp"
#include "job/key_text.hpp"

namespace pw {

struct JobKey {
  std::string key;            // e.g. "robot.l2", "gait.x2[1]", "solver.kappa", "output.best"
  std::string unit;           // SI unit, "1" dimensionless, "" not a quantity
  std::string default_value;  // in TOML syntax; "" when derived or none (see description)
  std::string description;    // one line, then what is allowed
  std::string table;          // "robot", "mass", ..., "sweep", "output", "optimize", "sensitivity", "" (title)
  bool numeric = false;       // a numeric parameter: may be a sweep axis or optimisation variable
};

// Every key in job-file order: the numeric parameters, then the table's rows.
std::vector<JobKey> job_keys();

// Every key a job may name (array element forms "gait.x2[k]" left out), in that order.
const std::vector<std::string>& known_job_keys();

// The listing as aligned text (`pipewalker keys`) and as a Markdown table (docs/KEYS.md).
std::string format_job_keys(const std::vector<JobKey>& keys);
std::string job_keys_markdown(const std::vector<JobKey>& keys);

// The resolved job as a job file: every design value after defaults and --set (values that follow
// others unless set are left out), then every study key that has a value, one `key = value` line
// each in table order. It parses back (io/job.hpp) to a job with the same fingerprint, wherever
// it is read: a points CSV is written inline. `computed_only` leaves out the keys that do not
// change what is computed (title, output.file); Digest writes large values as digests (the
// fingerprint's text: not for parsing back).
std::string resolved_job_text(const Job& job, TextMode mode = TextMode::Full, bool computed_only = false);

}  // namespace pw
