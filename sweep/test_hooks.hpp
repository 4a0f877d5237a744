// pipewalker/sweep/test_hooks.hpp — faults at chosen moments of a run, for tests only. Read from
// an environment variable only tests set (never in use, never by a timer):
//   PIPEWALKER_TEST_KILL_AT=chunk:K    SIGKILL right after this run's K-th chunk file is written (K >= 1)
//   PIPEWALKER_TEST_KILL_AT=analysis   SIGKILL in assembly once a study's analysis is computed and
//                                      written, before the output is closed and renamed
// The run dies as a killed process does: nothing is cleaned up, and --resume must end in the
// uninterrupted result.
#pragma once

#include <cstdint>
#include <string_view>

namespace pw {

// Kills the process when PIPEWALKER_TEST_KILL_AT names `moment` ("chunk" with `count` = K, or
// "analysis"); returns otherwise.
void test_kill_point(std::string_view moment, std::uint64_t count = 0);

}  // namespace pw
