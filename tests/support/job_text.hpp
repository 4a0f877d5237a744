// Test helper: the message with which the job reader refuses a job file's text.
#pragma once

#include <string>
#include <vector>

#include "tests/support/error_of.hpp"
#include "io/job.hpp"

namespace pw_test {

// The InputError's message when parse_job refuses `text` read as "job.toml" with the --set
// overrides `sets`, or "" when it reads it.
inline std::string parse_error(const std::string& text, const std::vector<std::string>& sets = {}) {
  return error_of([&] { pw::parse_job(text, "job.toml", sets); });
}

}  // namespace pw_test
