// pipewalker/sweep/test_hook.hpp — faults where a test says, never where a timer lands (TEST ONLY).
//
// The environment variable PIPEWALKER_TEST_HOOK, set only by pipewalker's own tests, names one
// fault: ACTION-after-chunk=K, ACTION-in-assembly=K or ACTION-after-analysis=1, where ACTION is
//   stop    the run's stop flag is set, as the first SIGINT sets it (the run stops as interrupted)
//   signal  the process sends itself SIGINT (signal-...=K:TERM for SIGTERM), through the handlers
//   kill    the process sends itself SIGKILL (nothing after it runs)
// "after-chunk=K": once this run has committed its K-th chunk file (K >= 1; counted in this run,
// chunks reused from an earlier run not counted); "in-assembly=K": once the output being assembled
// (final file or shard, by sweep, sensitivity, uncertainty or merge) has taken K chunks (K >= 1;
// a whole run fills its output as the chunks are computed, so there this lands among the chunks:
// chunk K - 1 put in, whether computed now or reused);
// "after-analysis=1": once a study's analysis (sweep/study_analysis.hpp) is written into the
// output being assembled, before it is closed and renamed.
// Unset (every user's case) it does nothing; a value it cannot read is refused (exit 2).
#pragma once

#include <atomic>
#include <cstdint>
#include <string_view>

namespace pw {

enum class TestHookPoint { AfterChunk, InAssembly, AfterAnalysis };

// Reads PIPEWALKER_TEST_HOOK once; throws InputError for a value it cannot read.
void check_test_hook();
// Called at each point with the count so far; fires the hook when it names this point and count.
// `stop`: the flag "stop" sets (may be null: then "stop" does nothing at this point).
void test_hook(TestHookPoint point, std::uint64_t count, const std::atomic<bool>* stop);

}  // namespace pw
