// pipewalker/io/job.hpp — job files (TOML) into the job's description (job/job.hpp).
//
// A job is a TOML file (toml++). Design keys (robot.*, mass.*, pipe.*, gait.*, env.*, drives.*,
// solver.*) default to the paper's values with the corrections of
// docs/MODEL.md#corrections-to-the-printed-paper, so a job holds only what differs. Every problem
// in a job is reported as pw::InputError naming the file and line or the key, and what was
// expected; the CLI turns it into exit code 2.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "job/job.hpp"

namespace pw {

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

// Decimals of the shortest fixed-point text that reads back as x (0.13: 2, 0.005: 3, 2: 0),
// -1 if none up to 15. Range axes store from + k step rounded to max(decimals(from),
// decimals(step)) decimals, and `report` prints axis values by the same rule.
int range_decimals(double x);

}  // namespace pw
