// pipewalker/cli/stop_signal.hpp — SIGINT/SIGTERM for the long commands (sweep, sensitivity):
// the first signal sets the stop flag the run polls (finished chunks stay on disk, the run can
// be resumed), a second one exits at once with 128 + signal.
#pragma once

#include <atomic>
#include <string>

namespace pw {
struct SweepSummary;
}

namespace pw::cli {

// Installs the handlers and returns the flag they set.
const std::atomic<bool>& install_stop_handlers();
// The first stopping signal received (SIGINT, SIGTERM), or 0.
int stop_signal();

// After a run the signal stopped: says how many chunks are done and kept where, and the command
// that continues it (`resume`); the exit code becomes 128 + signal (130 SIGINT, 143 SIGTERM).
void report_interrupted(const SweepSummary& s, const std::string& resume);

}  // namespace pw::cli
