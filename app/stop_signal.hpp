// pipewalker/app/stop_signal.hpp — SIGINT/SIGTERM for the long runs (sweep, sensitivity, the
// Python module's calls): the first signal sets the stop flag the run polls (finished chunks stay
// on disk, the run can be resumed); for the executable a second one exits at once with
// 128 + signal. One handler, one flag, for the executable and the Python module.
#pragma once

#include <atomic>
#include <csignal>

namespace pw::app {

// Installs the handlers for the rest of the process (the executable) and returns the flag they set.
const std::atomic<bool>& install_stop_handlers();
// The first stopping signal received (SIGINT, SIGTERM), or 0.
int stop_signal();

// For the length of one call (the Python module, whose own handler cannot run while the GIL is
// released): SIGINT sets the flag (cleared on entry); the previous handler is restored on exit.
class ScopedStopHandler {
 public:
  ScopedStopHandler();
  ~ScopedStopHandler();
  ScopedStopHandler(const ScopedStopHandler&) = delete;
  ScopedStopHandler& operator=(const ScopedStopHandler&) = delete;
  const std::atomic<bool>& flag() const;
  bool stopped() const { return flag().load(); }

 private:
  struct sigaction previous_ {};
  bool installed_ = false;
};

}  // namespace pw::app
