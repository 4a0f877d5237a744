// pipewalker/io/sweep_file.hpp — a sweep's HDF5 files (layout in HDF5_LAYOUT.md): the final
// file, and the "partial sweep" files (one format for the chunk files of a run in progress and
// for shard files) it is assembled from.
//
// Writers only write: results, the steps and the values each stored design was evaluated with
// all come in with the call. Readers verify: every dataset's Fletcher32 checksum, and every
// value against its field's domain (io/sweep_fields.hpp); anything wrong is a DamagedFile.
//
// The types every sweep file shares are in io/sweep_meta.hpp, the partial files in
// io/partial_file.hpp (both included here).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "io/partial_file.hpp"
#include "io/sweep_meta.hpp"

namespace pw {

// ---- the final sweep file ------------------------------------------------------------------

class SweepFileWriter {
 public:
  // Writes into a new `file` the common attributes, the coordinates and the per-design
  // datasets, unwritten.
  SweepFileWriter(hid_t file, const Job& job, const SweepMeta& meta);
  ~SweepFileWriter();
  SweepFileWriter(const SweepFileWriter&) = delete;
  SweepFileWriter& operator=(const SweepFileWriter&) = delete;

  // Writes the designs [begin, begin + columns.size()).
  void write(std::uint64_t begin, const SweepColumns& columns);
  // Creates /trajectories for `count` steps (nullopt: as many as come, the arrays growing with
  // them); then appends steps (in order), encoded with `runner` (set_encode_runner), or chunks
  // already encoded (the workers' or a chunk file's, verified there); write_encoded_steps returns
  // where each completed chunk now lies in the file (byte addresses, [array][chunk]).
  void begin_steps(std::optional<std::uint64_t> count);
  void write_steps(const StackedSteps& steps);
  std::vector<std::vector<std::uint64_t>> write_encoded_steps(const EncodedSteps& steps);
  void set_encode_runner(EncodeRunner runner);
  void finish(const SweepTiming& timing);

 private:
  struct Impl;
  Impl* impl_;
};

// ---- reading a final sweep file (report, optimize --from) ------------------------------------

struct SweepFileContents {
  std::string kind;
  SweepPart part;
  std::string instruction_set;  // the builds that computed it (SweepMeta::instruction_set)
  std::vector<AxisColumn> axes;              // the dimensions' coordinates (`design`, `zip` among them)
  std::vector<CoordinateVariable> variables;  // sampled sets, point lists, zip: the varied keys
  std::vector<CoordinateVariable> scenarios;  // [scenarios]: each key's value per scenario (over "scenario")
  SweepColumns columns;  // every design, C order (columns.V_exact_scenario with [scenarios])

  // The parameter keys the designs vary: the grid axes (not `design`/`zip`), then the
  // coordinate variables, in file order; and design i's value of each.
  std::vector<std::string> varied_keys() const;
  std::vector<double> varied_values(std::uint64_t i) const;
};
// Reads and verifies (checksums, domains) a final sweep file; throws InputError / DamagedFile.
// `role` names the file's role in messages (e.g. "--from").
SweepFileContents read_sweep_file(const std::string& path, const std::string& role = "");

// Root string attribute of any file, or nullopt.
std::optional<std::string> read_root_string_attribute(const std::string& path, const std::string& name);

// The versions a pipewalker file records (root attributes pipewalker_version, format_version;
// "" / 0 where missing), or nullopt for a file HDF5 cannot open.
struct FileVersions {
  std::string pipewalker_version;
  int format_version = 0;
};
std::optional<FileVersions> read_file_versions(const std::string& path);

// The distinct instruction sets of `lists` (each one value or a ", "-joined list), in order of
// first appearance, ", "-joined: what a file assembled from files of these builds records.
std::string join_instruction_sets(const std::vector<std::string>& lists);

}  // namespace pw
