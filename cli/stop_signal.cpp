#include "cli/stop_signal.hpp"

#include <csignal>
#include <cstdio>

#include <unistd.h>

#include "cli/commands.hpp"
#include "sweep/run.hpp"

namespace pw::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};  // the first stopping signal, for the exit code 128 + signal
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  if (g_stop.load()) _exit(128 + sig);  // second signal: stop now (finished chunks are on disk)
  g_signal.store(sig);
  g_stop.store(true);
}

}  // namespace

const std::atomic<bool>& install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return g_stop;
}

int stop_signal() { return g_signal.load(); }

void report_interrupted(const SweepSummary& s, const std::string& resume) {
  std::fprintf(stderr,
               "pipewalker: interrupted: %llu of %llu chunks done, kept in %s\n"
               "  continue with: %s\n",
               static_cast<unsigned long long>(s.chunks_done), static_cast<unsigned long long>(s.chunks_total),
               chunk_directory(s.output).c_str(), resume.c_str());
  const int sig = stop_signal();
  set_exit_code(128 + (sig > 0 ? sig : SIGINT));
}

}  // namespace pw::cli
