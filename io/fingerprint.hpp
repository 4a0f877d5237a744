// pipewalker/io/fingerprint.hpp — the job's fingerprint (job/fingerprint.hpp) for this build's
// files, and the version check of a file pipewalker reads back.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "io/job.hpp"
#include "job/fingerprint.hpp"

namespace pw {

// Version of the layout of pipewalker's HDF5 files (io/HDF5_LAYOUT.md); part of every fingerprint.
inline constexpr int kFileFormatVersion = 4;

// The fingerprint of `job` for files of `format_version`, written by pipewalker `version`.
inline JobFingerprint resolved_fingerprint(const Job& job, int format_version = kFileFormatVersion,
                                           std::string_view version = PIPEWALKER_VERSION) {
  return fingerprint_of(job, format_version, version);
}

// Refuses (InputError, exit 2) a file written by another pipewalker version or in another format
// version, naming both versions: "'FILE' was written by pipewalker 0.1.0 (format 1); this is
// pipewalker 0.2.0 (format 2): refusing to ACTION it".
void require_same_version(const std::string& file, std::string_view file_version, int file_format,
                          std::string_view action);

}  // namespace pw
