// pipewalker/cli/interrupted.hpp — what the executable says after a run a signal stopped.
#pragma once

#include <string>

#include "sweep/run.hpp"

namespace pw::cli {

// Says how many chunks are done and kept where, and the command that continues it (`resume`);
// the exit code becomes 128 + signal (130 SIGINT, 143 SIGTERM).
void report_interrupted(const SweepSummary& s, const std::string& resume);

}  // namespace pw::cli
