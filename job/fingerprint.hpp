// pipewalker/job/fingerprint.hpp — what a result was computed from, as text and as a 64-bit hash.
//
// The fingerprint is the RESOLVED job, not its text: the resolved job (job/keys.hpp) without the
// keys that do not change what is computed (title, output.file) and with a point list's designs
// as a digest, after lines naming the file format version, the pipewalker version and the study
// the run computes (job/job.hpp: Study).
// Comments, key order and layout of the job file, and where the output goes, do not matter.
// The hash is FNV-1a 64 of the text: stable across platforms and builds.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "job/job.hpp"

namespace pw {

struct JobFingerprint {
  std::uint64_t hash = 0;
  std::string text;  // canonical "key = value" lines, one per setting (stored in files)
};

// The fingerprint of `job` for files of `format_version`, written by pipewalker `version`.
JobFingerprint fingerprint_of(const Job& job, int format_version, std::string_view version);

// FNV-1a 64 of `text`.
std::uint64_t fingerprint_hash(std::string_view text);

}  // namespace pw
