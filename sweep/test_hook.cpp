// pipewalker/sweep/test_hook.cpp — PIPEWALKER_TEST_HOOK (TEST ONLY; see sweep/test_hook.hpp).
#include "sweep/test_hook.hpp"

#include <csignal>
#include <cstdlib>
#include <optional>
#include <string>

#include "job/job.hpp"

namespace pw {
namespace {

struct Hook {
  enum class Action { Stop, Signal, Kill } action = Action::Stop;
  TestHookPoint point = TestHookPoint::AfterChunk;
  std::uint64_t count = 0;
  int signal = SIGINT;
};

std::optional<Hook> parse_hook(const std::string& text) {
  const auto bad = [&]() -> InputError {
    return InputError("PIPEWALKER_TEST_HOOK='" + text +
                      "': expected stop|signal|kill-after-chunk=K, stop|signal|kill-in-assembly=K or "
                      "stop|signal|kill-after-analysis=1 (K >= 1; "
                      "signal-...=K:TERM for SIGTERM); this variable is for pipewalker's tests only");
  };
  Hook h;
  const auto dash = text.find('-'), eq = text.find('=');
  if (dash == std::string::npos || eq == std::string::npos || eq < dash) throw bad();
  const std::string action = text.substr(0, dash), point = text.substr(dash + 1, eq - dash - 1);
  std::string count = text.substr(eq + 1);
  if (action == "stop") h.action = Hook::Action::Stop;
  else if (action == "signal") h.action = Hook::Action::Signal;
  else if (action == "kill") h.action = Hook::Action::Kill;
  else throw bad();
  if (point == "after-chunk") h.point = TestHookPoint::AfterChunk;
  else if (point == "in-assembly") h.point = TestHookPoint::InAssembly;
  else if (point == "after-analysis") h.point = TestHookPoint::AfterAnalysis;
  else throw bad();
  if (const auto colon = count.find(':'); colon != std::string::npos) {
    const std::string sig = count.substr(colon + 1);
    count.resize(colon);
    if (h.action != Hook::Action::Signal || (sig != "TERM" && sig != "INT")) throw bad();
    h.signal = sig == "TERM" ? SIGTERM : SIGINT;
  }
  if (count.empty() || count.size() > 12 || count.find_first_not_of("0123456789") != std::string::npos) throw bad();
  h.count = std::stoull(count);
  if (h.count == 0) throw bad();
  return h;
}

const std::optional<Hook>& hook() {
  static const std::optional<Hook> h = [] {
    const char* v = std::getenv("PIPEWALKER_TEST_HOOK");
    return v && *v ? parse_hook(v) : std::nullopt;
  }();
  return h;
}

}  // namespace

void check_test_hook() { (void)hook(); }

void test_hook(TestHookPoint point, std::uint64_t count, const std::atomic<bool>* stop) {
  const std::optional<Hook>& h = hook();
  if (!h || h->point != point || h->count != count) return;
  switch (h->action) {
    case Hook::Action::Stop:
      if (stop) const_cast<std::atomic<bool>*>(stop)->store(true);
      break;
    case Hook::Action::Signal:
      std::raise(h->signal);
      break;
    case Hook::Action::Kill:
      std::raise(SIGKILL);
      break;
  }
}

}  // namespace pw
