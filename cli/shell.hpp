// pipewalker/cli/shell.hpp — shell quoting for the commands pipewalker suggests ("continue with:").
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pw::cli {

// `s` as one POSIX shell word: unchanged when it holds only safe characters, else in single
// quotes with each ' written as '\''. The empty string is ''.
inline std::string shell_quote(std::string_view s) {
  constexpr std::string_view safe =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%^";
  if (!s.empty() && s.find_first_not_of(safe) == std::string_view::npos) return std::string(s);
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

// The command that continues an interrupted `pipewalker COMMAND JOB ...` run as it was given:
// every --set, -o and --shard, --force (still needed to replace an existing output), then
// --resume; every word shell-quoted.
inline std::string resume_command(std::string_view command, const std::string& job, const std::vector<std::string>& sets,
                                  const std::string& output, const std::string& shard, bool force) {
  std::string s = "pipewalker " + std::string(command) + " " + shell_quote(job);
  for (const auto& v : sets) s += " --set " + shell_quote(v);
  if (!output.empty()) s += " -o " + shell_quote(output);
  if (!shard.empty()) s += " --shard " + shell_quote(shard);
  if (force) s += " --force";
  return s + " --resume";
}

// CLI11 check for options that must not be empty ("-o ''" is refused, not taken for the default).
inline std::string refuse_empty(const std::string& value) {
  return value.empty() ? std::string("expected a non-empty value, got an empty string") : std::string();
}

}  // namespace pw::cli
