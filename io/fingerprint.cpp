// pipewalker/io/fingerprint.cpp — see io/fingerprint.hpp.
#include "io/fingerprint.hpp"

namespace pw {

void require_same_version(const std::string& file, std::string_view file_version, int file_format,
                          std::string_view action) {
  if (file_version == PIPEWALKER_VERSION && file_format == kFileFormatVersion) return;
  auto describe = [](std::string_view v, int f) {
    return "pipewalker " + (v.empty() ? std::string("(unknown version)") : std::string(v)) + " (file format " +
           (f > 0 ? std::to_string(f) : std::string("unknown")) + ")";
  };
  throw InputError("'" + file + "' was written by " + describe(file_version, file_format) + "; this is " +
                   describe(PIPEWALKER_VERSION, kFileFormatVersion) + ": refusing to " + std::string(action) +
                   " it; rerun it with this version");
}

}  // namespace pw
