// pipewalker/sweep/threads.hpp — the one limit on worker threads (-j, threads=): 0 means all
// cores, else 1..kMaxThreads. Checked before TBB is asked for an arena (a huge request would
// make it fail or exhaust the process instead of a clear error).
#pragma once

#include <string>
#include <string_view>

#include "job/input_error.hpp"

namespace pw {

inline constexpr int kMaxThreads = 4096;

// Throws InputError "<option>: expected a number of threads from 1 to 4096 (0: all cores), got N".
inline void check_threads(int threads, std::string_view option) {
  if (threads < 0 || threads > kMaxThreads)
    throw InputError(std::string(option) + ": expected a number of threads from 1 to " + std::to_string(kMaxThreads) +
                     " (0: all cores), got " + std::to_string(threads));
}

}  // namespace pw
