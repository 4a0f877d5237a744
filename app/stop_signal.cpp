#include "app/stop_signal.hpp"

#include <unistd.h>

namespace pw::app {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};             // the first stopping signal, for the exit code 128 + signal
std::atomic<bool> g_exit_on_second{true}; // the executable's second signal exits at once
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  if (g_stop.load() && g_exit_on_second.load()) _exit(128 + sig);  // finished chunks are on disk
  if (g_signal.load() == 0) g_signal.store(sig);
  g_stop.store(true);
}

struct sigaction stop_action() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  return sa;
}

}  // namespace

const std::atomic<bool>& install_stop_handlers() {
  const struct sigaction sa = stop_action();
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

int stop_signal() { return g_signal.load(); }

ScopedStopHandler::ScopedStopHandler() {
  g_exit_on_second.store(false);
  g_stop.store(false);
  g_signal.store(0);
  const struct sigaction sa = stop_action();
  installed_ = ::sigaction(SIGINT, &sa, &previous_) == 0;
}

ScopedStopHandler::~ScopedStopHandler() {
  if (installed_) ::sigaction(SIGINT, &previous_, nullptr);
}

const std::atomic<bool>& ScopedStopHandler::flag() const { return g_stop; }

}  // namespace pw::app
