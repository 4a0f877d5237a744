// pipewalker/cli/stop_signal.hpp — SIGINT/SIGTERM for the long commands (sweep, sensitivity):
// the first signal sets the stop flag the run polls (finished chunks stay on disk, the run can
// be resumed), a second one exits at once with 128 + signal.
#pragma once

#include <atomic>

namespace pw::cli {

// Installs the handlers and returns the flag they set.
const std::atomic<bool>& install_stop_handlers();
// The first stopping signal received (SIGINT, SIGTERM), or 0.
int stop_signal();

}  // namespace pw::cli
