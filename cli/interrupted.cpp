#include "cli/interrupted.hpp"

#include <csignal>
#include <cstdio>

#include "app/stop_signal.hpp"
#include "cli/commands.hpp"

namespace pw::cli {

void report_interrupted(const SweepSummary& s, const std::string& resume) {
  std::fprintf(stderr,
               "pipewalker: interrupted: %llu of %llu chunks done, kept in %s\n"
               "  continue with: %s\n",
               static_cast<unsigned long long>(s.chunks_done), static_cast<unsigned long long>(s.chunks_total),
               chunk_directory(s.output).c_str(), resume.c_str());
  const int sig = app::stop_signal();
  set_exit_code(128 + (sig > 0 ? sig : SIGINT));
}

}  // namespace pw::cli
