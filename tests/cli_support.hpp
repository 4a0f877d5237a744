// Shared by the tests that run the built `pipewalker` executable.
#pragma once

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace pw_test {

inline const std::string kExe = PIPEWALKER_BINARY_DIR "/bin/pipewalker";

struct CliResult {
  int code = -1;  // exit code, -1 if killed by a signal
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Runs `pipewalker ARGS` (ARGS already shell-quoted) in `cwd` (empty: here), capturing stdout and
// stderr; `scratch` is a directory for the captured stderr.
inline CliResult run_pipewalker(const std::filesystem::path& scratch, const std::string& args,
                                const std::filesystem::path& cwd = {}) {
  const std::filesystem::path err = scratch / "stderr.txt";
  std::string cmd = "'" + kExe + "' " + args + " 2>'" + err.string() + "'";
  if (!cwd.empty()) cmd = "cd '" + cwd.string() + "' && " + cmd;
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err);
  std::filesystem::remove(err);
  return r;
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

}  // namespace pw_test
