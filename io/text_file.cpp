// pipewalker/io/text_file.cpp — see io/text_file.hpp.
#include "io/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "job/input_error.hpp"

namespace pw {
namespace {
std::string size_text(std::uint64_t bytes) {
  if (bytes % (std::uint64_t(1) << 30) == 0) return std::to_string(bytes >> 30) + " GiB";
  return std::to_string(bytes >> 20) + " MiB";
}
}  // namespace

std::string read_text_file(const std::string& path, std::string_view what, std::uint64_t max_bytes) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw InputError("cannot open " + std::string(what) + " '" + path + "': " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  std::size_t got = 0;
  bool too_large = false;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) {
    if (text.size() + got > max_bytes) {
      too_large = true;
      break;
    }
    text.append(buf, got);
  }
  const bool bad = !too_large && std::ferror(f) != 0;
  const int err = errno;
  std::fclose(f);
  if (too_large)
    throw InputError(std::string(what) + " '" + path + "' is larger than " + size_text(max_bytes) +
                     " (is it the right file?)");
  if (bad) throw InputError("cannot read " + std::string(what) + " '" + path + "': " + std::strerror(err));
  return text;
}

std::string_view without_bom(std::string_view text) {
  return text.starts_with("\xEF\xBB\xBF") ? text.substr(3) : text;
}

}  // namespace pw
