// pipewalker/io/step_file.hpp — HDF5 output common to every command (io/HDF5_LAYOUT.md).
//
// write_step: one step's trajectories into a group. write_common_attributes: the root attributes
// of every file. write_file_atomically: create a file under a temporary name, close it (checked)
// and rename it into place. Everything goes through the C layer of io/hdf5.hpp.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/model.hpp"
#include "core/step.hpp"
#include "io/fingerprint.hpp"
#include "io/hdf5.hpp"
#include "io/job.hpp"

namespace pw {

// A write that failed (disk full, quota, I/O error, unwritable directory): the message is one
// line naming the path and the OS's reason. The CLI exits 1.
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The step datasets and group attributes of io/HDF5_LAYOUT.md ("A step") in `group`: the
// arrays of PW_STEP_ARRAYS over (sample, ...), with the label coordinates.
void write_step(hid_t group, const Model& model, const StepTrajectory& step);

// The step coordinates `sample` (0..n-1), `leg` (1..8), and the string label coordinates
// `joint` ("hip", "knee"), `axis` ("x", "y"), `component` ("F", "N", "Phi") in `loc`.
struct StepScales {
  h5::Handle sample, leg, joint, axis, component;
  hid_t of(std::string_view dim) const;
};
StepScales write_step_scales(hid_t loc, int n_samples);
// The same coordinates as data (the Python module's step): numbers or labels, units, long_name.
struct StepCoordinate {
  std::string name;
  std::vector<std::int32_t> numbers;  // sample, leg
  std::vector<std::string> labels;    // joint, axis, component
  std::string units, long_name;
};
std::vector<StepCoordinate> step_coordinates(int n_samples);

// `design.<key>` for every key of core/parameters.hpp (whole-array keys as 4-element arrays),
// the derived `design.h`, `design.lift`, `design.a2`, `design.b2`, `design.I2`, and the solver's
// string settings (`design.solver.kappa`, `design.solver.mode`, `design.gait.lift_rule`).
void write_design_attributes(hid_t object, const Model& model);

// Root attributes of every file: common_attributes (io/file_attributes.hpp), written.
// `fingerprint`: the job's resolved fingerprint when the caller has it (computed once per run).
void write_common_attributes(hid_t file, std::string_view kind, const Job& job, std::string_view instruction_set = {},
                             const JobFingerprint* fingerprint = nullptr);

// A whole "step" file (what `pipewalker simulate` writes): the common attributes and the step
// at the root, atomically (refuses an existing `path` unless force).
void write_step_file(const std::string& path, bool force, const Job& job, const Model& model, const StepTrajectory& step);

// Creates `path + ".part-<host>-<pid>"` (part_file_path), calls fill, closes it (a failed close is a failed write) and
// moves it to `path` with commit_file (io/output_safety.hpp): without force, a `path` that
// exists at the start (InputError) or appeared meanwhile (OutputExistsError) is never replaced.
// Removes the partial file if anything throws. HDF5 errors become WriteError naming `path`.
void write_file_atomically(const std::string& path, bool force, const std::function<void(hid_t file)>& fill);

// The same as an object, for a file filled over a while (a sweep's output, written as its chunks
// are computed): the partial file is created by the constructor, filled by write() (any number of
// times), moved to `path` by commit(); a PartFile destroyed uncommitted removes its partial file.
class PartFile {
 public:
  PartFile(const std::string& path, bool force);  // the checks and errors of write_file_atomically
  // The partial file at `part` (not PATH.part-HOST-PID), kept when `keep`: left in place by an
  // error or by the destructor (a run's output in its chunk directory, which chunk files refer to).
  PartFile(const std::string& path, bool force, const std::string& part, bool keep);
  ~PartFile();
  PartFile(const PartFile&) = delete;
  PartFile& operator=(const PartFile&) = delete;
  // Calls fill on the open file; an HDF5 error becomes a WriteError naming `path` and removes the
  // partial file (as does any other error thrown by fill).
  void write(const std::function<void(hid_t file)>& fill);
  // Has the OS start writing what the file holds so far to the disk, without waiting for it
  // (sync_file_range): a file filled over a whole run then finds little left for commit's fsync.
  void start_writeback();
  // Makes what the file holds so far durable (fdatasync); a failure is a WriteError naming it.
  void sync_data();
  const std::string& part_path() const;
  void commit();

 private:
  struct Impl;
  Impl* impl_;
  template <class F>
  void guarded(const char* what, F&& step);
};

// Turns an HDF5 error while writing `path` into a WriteError ("cannot write 'path': reason").
[[noreturn]] void throw_write_error(const std::string& path, const h5::H5Error& e);

}  // namespace pw
