// pipewalker/sweep/manifest.hpp — OUT.chunks/MANIFEST: which run the chunk files belong to.
//
// A few "key value" lines after the header line "pipewalker sweep chunks": job_fingerprint,
// n_designs, chunk_size, shard, job_path, pipewalker_version, format_version. Written atomically
// (MANIFEST.tmp, fsync, rename, fsync of the directory). Reading names the file and line of
// anything malformed (InputError), so a damaged manifest is never taken for another job.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace pw {

struct Manifest {
  std::string fingerprint, job_path, shard;
  std::uint64_t n_designs = 0, chunk_size = 0;
  std::string pipewalker_version;  // of the run that made the directory
  int format_version = 0;
};

std::string manifest_path(const std::string& dir);  // DIR/MANIFEST

void write_manifest(const std::string& dir, const Manifest& m);

// nullopt when DIR/MANIFEST does not exist; InputError naming "DIR/MANIFEST:LINE" and what was
// expected for a header, key or value it cannot read, or a missing key.
std::optional<Manifest> read_manifest(const std::string& dir);

}  // namespace pw
