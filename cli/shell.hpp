// pipewalker/cli/shell.hpp — shell quoting for the commands pipewalker suggests ("continue with:").
#pragma once

#include <string>
#include <string_view>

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

// CLI11 check for options that must not be empty ("-o ''" is refused, not taken for the default).
inline std::string refuse_empty(const std::string& value) {
  return value.empty() ? std::string("expected a non-empty value, got an empty string") : std::string();
}

}  // namespace pw::cli
