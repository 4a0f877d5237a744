// pipewalker/sweep/test_hooks.cpp — see sweep/test_hooks.hpp.
#include "sweep/test_hooks.hpp"

#include <csignal>
#include <cstdlib>
#include <string>

namespace pw {

void test_kill_point(std::string_view moment, std::uint64_t count) {
  static const char* const at = std::getenv("PIPEWALKER_TEST_KILL_AT");
  if (!at) return;
  const std::string want = count ? std::string(moment) + ":" + std::to_string(count) : std::string(moment);
  if (want == at) std::raise(SIGKILL);
}

}  // namespace pw
