// Shared by the tests that run the built `pipewalker` executable: a scratch directory per test,
// running the CLI (through a shell, or fork/exec in the background), waiting for it, killing it,
// and the long job the interruption tests stop.
#pragma once

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <algorithm>
#include <cstdint>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace pw_test {

inline const std::string kExe = PIPEWALKER_BINARY_DIR "/bin/pipewalker";

// ~290k cheap designs: several seconds at -j 2 (the sweep the interruption tests stop).
inline const std::string kLongSweep = R"(
[gait]
tau_ratio = 0.05   # 20 samples resolve the safety interval (solver.samples >= 1 / tau1)
[solver]
samples = 20
[sweep]
axes = [
  { key = "robot.l2", from = 0.13, to = 0.25, step = 0.002 },
  { key = "gait.s", from = 0.02, to = 0.40, step = 0.005 },
  { key = "gait.x2", from = -0.15, to = 0.15, step = 0.005 },
]
)";

struct CliResult {
  int code = -1;  // exit code; run_pipewalker: -1 if killed by a signal; run_argv: 128 + signal
  std::string out, err;
  double seconds = 0;  // wall time (run_argv)
  long peak_rss_kb = 0;  // the process's peak resident memory (run_argv: getrusage's ru_maxrss)
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// `s` as one shell word.
inline std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// `x` with 17 significant digits (reads back as the same double).
inline std::string g17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Runs the shell command `cmd`, returning its exit status (-1 if killed by a signal) and stdout.
struct ShellResult {
  int code = -1;
  std::string out;
};
inline ShellResult read_command(const std::string& cmd) {
  ShellResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}
// The same with stderr into the output.
inline ShellResult run_shell(const std::string& cmd) { return read_command(cmd + " 2>&1"); }

// Runs `pipewalker ARGS` (ARGS already shell-quoted) in `cwd` (empty: here), capturing stdout and
// stderr; `scratch` is a directory for the captured stderr.
inline CliResult run_pipewalker(const std::filesystem::path& scratch, const std::string& args,
                                const std::filesystem::path& cwd = {}) {
  const std::filesystem::path err = scratch / "stderr.txt";
  std::string cmd = "'" + kExe + "' " + args + " 2>'" + err.string() + "'";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  const ShellResult s = read_command(cmd);
  CliResult r;
  r.code = s.code;
  r.out = s.out;
  r.err = slurp(err);
  std::filesystem::remove(err);
  return r;
}

// The test hook (sweep/test_hook.hpp) as an environment entry for start_pipewalker / run_argv:
// e.g. hook("kill-after-chunk=3"), hook("signal-after-chunk=1:TERM"), hook("stop-in-assembly=2").
inline std::vector<std::string> hook(const std::string& fault) { return {"PIPEWALKER_TEST_HOOK=" + fault}; }

// Starts `pipewalker ARGS...` (no shell) in `cwd` (empty: here) with stdin from /dev/null and
// stdout, stderr into the files `out`, `err`, and `env` ("NAME=VALUE") added to the environment;
// returns its pid.
inline pid_t start_pipewalker(const std::vector<std::string>& args, const std::filesystem::path& out,
                              const std::filesystem::path& err, const std::filesystem::path& cwd = {},
                              const std::vector<std::string>& env = {}) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!cwd.empty() && chdir(cwd.c_str()) != 0) _exit(127);
    for (const auto& e : env) {
      const auto eq = e.find('=');
      setenv(e.substr(0, eq).c_str(), e.substr(eq + 1).c_str(), 1);
    }
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    const int devnull = open("/dev/null", O_RDONLY);
    dup2(devnull, 0);
    std::vector<char*> argv{const_cast<char*>(kExe.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(kExe.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// Waits for `pid`: its exit code, or 128 + the signal that killed it (and its peak memory, kB).
inline int wait_code(pid_t pid, long* peak_rss_kb = nullptr) {
  int status = 0;
  struct rusage use {};
  wait4(pid, &status, 0, &use);
  if (peak_rss_kb) *peak_rss_kb = use.ru_maxrss;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

// Runs `pipewalker ARGS...` (no shell) in `cwd` to the end, stdout and stderr through files in
// `scratch`: exit code (128 + signal), output, wall time.
inline CliResult run_argv(const std::filesystem::path& scratch, const std::vector<std::string>& args,
                          const std::filesystem::path& cwd = {}, const std::vector<std::string>& env = {}) {
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const auto t0 = std::chrono::steady_clock::now();
  CliResult r;
  r.code = wait_code(start_pipewalker(args, out, err, cwd, env), &r.peak_rss_kb);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

// Waits until `file` exists, at most `limit`; a timeout is a test failure (returns false).
[[nodiscard]] inline bool wait_for_file(const std::string& file, std::chrono::seconds limit = std::chrono::seconds(60),
                                        std::chrono::milliseconds poll = std::chrono::milliseconds(20)) {
  const auto t0 = std::chrono::steady_clock::now();
  while (!std::filesystem::exists(file)) {
    if (std::chrono::steady_clock::now() - t0 >= limit) {
      ADD_FAILURE() << "timed out after " << limit.count() << " s waiting for " << file;
      return false;
    }
    std::this_thread::sleep_for(poll);
  }
  return true;
}

// The seed of a test's random choices: PIPEWALKER_TEST_SEED when set (to reproduce a run), else
// a fresh one; printed either way, so every failure can be run again with its seed.
inline std::uint32_t test_seed() {
  std::uint32_t seed = 0;
  if (const char* s = std::getenv("PIPEWALKER_TEST_SEED"); s && *s)
    seed = std::uint32_t(std::strtoul(s, nullptr, 10));
  else
    seed = std::random_device{}();
  std::printf("[ seed     ] PIPEWALKER_TEST_SEED=%u (%s)\n", seed,
              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::fflush(stdout);
  return seed;
}

// The chunk files in OUT.chunks.
inline int chunk_files_in(const std::string& out) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(out + ".chunks", ec))
    n += e.path().filename().string().rfind("chunk-", 0) == 0 && e.path().extension() == ".h5";
  return n;
}

// Runs `args` (writing `out`, a sweep of `n_chunks` chunks) `kills` times, each killed with
// SIGKILL at a point drawn from `rng` (the test hook: after the K-th chunk file this run commits,
// or while assembling, after K chunks), every run after the first with --resume; each run must
// die of the kill (a run that finishes instead fails the test). After each kill one of the chunk
// files left, or the output being written that they refer to (part-NNNNNNNN.h5), may be damaged
// (`damage`: flips bytes inside it), to be named and its chunks computed again.
// Returns the kills done.
inline int sigkill_at_hooked_points(const std::vector<std::string>& args, const std::string& out,
                                    const std::filesystem::path& scratch, int n_chunks, int kills, std::mt19937& rng,
                                    const std::function<void(const std::string& chunk_file)>& damage = nullptr) {
  int killed = 0;
  for (int k = 0; k < kills; ++k) {
    std::vector<std::string> a = args;
    if (k > 0) a.push_back("--resume");
    const int left = n_chunks - chunk_files_in(out);
    std::string fault;
    if (left >= 2 && std::uniform_int_distribution<int>(0, 3)(rng) != 0) {  // mostly mid-computation
      fault = "kill-after-chunk=" + std::to_string(std::uniform_int_distribution<int>(1, left - 1)(rng));
    } else {
      fault = "kill-in-assembly=" + std::to_string(std::uniform_int_distribution<int>(1, n_chunks)(rng));
    }
    std::printf("[ fault    ] run %d: PIPEWALKER_TEST_HOOK=%s (%d of %d chunks to compute)\n", k + 1, fault.c_str(),
                left, n_chunks);
    std::fflush(stdout);
    const pid_t pid = start_pipewalker(a, scratch / "o.txt", scratch / "e.txt", {}, hook(fault));
    const int code = wait_code(pid);
    EXPECT_EQ(code, 128 + SIGKILL) << fault << "\n" << slurp(scratch / "e.txt");
    if (code != 128 + SIGKILL) return killed;
    ++killed;
    if (damage && chunk_files_in(out) > 0 && std::uniform_int_distribution<int>(0, 1)(rng) == 1) {
      std::vector<std::string> files;
      for (const auto& e : std::filesystem::directory_iterator(out + ".chunks")) {
        const std::string name = e.path().filename().string();  // a chunk file, or the output being written
        if ((name.rfind("chunk-", 0) == 0 || name.rfind("part-", 0) == 0) && e.path().extension() == ".h5")
          files.push_back(e.path().string());
      }
      std::sort(files.begin(), files.end());
      const std::string victim = files[std::uniform_int_distribution<std::size_t>(0, files.size() - 1)(rng)];
      std::printf("[ fault    ] damaged %s\n", victim.c_str());
      damage(victim);
    }
  }
  return killed;
}

// Changes (XOR 0x5A) 64 bytes in the second half of `file` (inside its data, past the superblock and headers).
inline void flip_bytes(const std::string& file, std::mt19937& rng) {
  std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(0, std::ios::end);
  const auto size = std::streamoff(f.tellg());
  const auto at = std::uniform_int_distribution<std::streamoff>(size / 2, std::max<std::streamoff>(size / 2, size - 65))(rng);
  std::vector<char> b(64);
  f.seekg(at);
  f.read(b.data(), 64);
  for (char& c : b) c = char(c ^ 0x5A);  // not ~c: Fletcher32 cannot tell a 0x0000 word from 0xFFFF
  f.seekp(at);
  f.write(b.data(), 64);
}

// The number after the first "key": in a JSON text, NaN if absent.
inline double json_value(const std::string& json, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  auto p = json.find(k);
  if (p == std::string::npos) return std::nan("");
  p += k.size();
  while (p < json.size() && json[p] == ' ') ++p;
  return std::strtod(json.c_str() + p, nullptr);
}

// A test with its own scratch directory, TMP/<prefix><pid>_<test name>, made empty before the
// test and removed after it (kept after a failure with `keep_on_failure`, to look into).
class ScratchTest : public ::testing::Test {
 protected:
  explicit ScratchTest(std::string prefix, bool keep_on_failure = false)
      : prefix_(std::move(prefix)), keep_on_failure_(keep_on_failure) {}
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix_ + std::to_string(::getpid()) + "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!(keep_on_failure_ && HasFailure())) std::filesystem::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // Writes `text` to NAME in the scratch directory (its directories made); returns the path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

  std::filesystem::path dir_;

 private:
  std::string prefix_;
  bool keep_on_failure_;
};

}  // namespace pw_test
