// pipewalker/io/fingerprint.hpp — what a result was computed from, as text and as a 64-bit hash.
//
// The fingerprint is the RESOLVED job, not its text: every design value after defaults and
// --set (derived values that follow others are "default"), the sweep axes with their values,
// the solver settings, the output settings that change what is computed (trajectories, best)
// and the [optimize] settings, plus the file format version and the pipewalker version.
// Comments, key order and layout of the job file, and where the output goes, do not matter.
// Numbers are written in their shortest round-trip form, so equal values give equal text.
// The hash is FNV-1a 64 of the canonical text: stable across platforms and builds.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "io/job.hpp"

namespace pw {

// Version of the layout of pipewalker's HDF5 files (io/HDF5_LAYOUT.md); part of every fingerprint.
inline constexpr int kFileFormatVersion = 2;

struct JobFingerprint {
  std::uint64_t hash = 0;
  std::string text;  // canonical "key = value" lines, one per setting (stored in files)
};

// The fingerprint of `job` for files of `format_version`, written by pipewalker `version`.
JobFingerprint resolved_fingerprint(const Job& job, int format_version = kFileFormatVersion,
                                    std::string_view version = PIPEWALKER_VERSION);

// FNV-1a 64 of `text`.
std::uint64_t fingerprint_hash(std::string_view text);

// Refuses (InputError, exit 2) a file written by another pipewalker version or in another format
// version, naming both versions: "'FILE' was written by pipewalker 0.1.0 (format 1); this is
// pipewalker 0.2.0 (format 2): refusing to ACTION it".
void require_same_version(const std::string& file, std::string_view file_version, int file_format,
                          std::string_view action);

}  // namespace pw
