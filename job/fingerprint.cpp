// pipewalker/job/fingerprint.cpp — see job/fingerprint.hpp.
#include "job/fingerprint.hpp"

#include "job/keys.hpp"

namespace pw {

std::uint64_t fingerprint_hash(std::string_view text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

JobFingerprint fingerprint_of(const Job& job, int format_version, std::string_view version) {
  std::string t = "format_version = " + std::to_string(format_version) + "\npipewalker_version = " +
                  toml_text::quoted(version) + "\n";
  t += "study = " + toml_text::quoted(word(job.study)) + "\n";  // one job, several studies: never mixed
  t += resolved_job_text(job, TextMode::Digest, /*computed_only=*/true);
  return {fingerprint_hash(t), std::move(t)};
}

}  // namespace pw
