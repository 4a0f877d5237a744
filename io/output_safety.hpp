// pipewalker/io/output_safety.hpp — what pipewalker may write, replace and delete.
//
// Every output is checked before any computing (check_output_path): not empty, not a directory,
// not ending in '/', not one of the run's inputs (same inode or same resolved path), and in a
// directory that can be written (the OS's reason otherwise). The final commit (commit_file) cannot
// replace a file that appeared meanwhile unless replacing was asked for: renameat2 with
// RENAME_NOREPLACE (link() + unlink() where the file system lacks it) instead of a check followed by
// rename(). Directories pipewalker makes (OUT.chunks) carry a marker file; one without it — or a
// symlink whose target lacks it — is never emptied or removed. Partial files OUT.part-HOST-PID of
// processes of this host that no longer exist are removed by the next run for the same output
// (on a shared file system another host's part file is never removed: its PID cannot be asked).
// Every refusal is an InputError (exit 2) naming the path.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/job.hpp"

namespace pw {

// The final file exists and was not to be replaced (another writer finished first).
class OutputExistsError : public InputError {
 public:
  using InputError::InputError;
};

// An input of a run, for the message: {"job file", "j.toml"}, {"--from file", "s.h5"}, {"shard", ...}.
struct InputFile {
  std::string what, path;
};

// Refuses an output path that is empty, ends in '/', is a directory, is the same file as any of
// `inputs` (with or without --force), is a symlink (dangling or not: the final rename would
// replace the link), or whose directory (the nearest existing ancestor, when
// the directory is still to be made) is not writable. `what` names the output in messages.
void check_output_path(const std::string& output, const std::vector<InputFile>& inputs,
                       std::string_view what = "output");

// Whether two paths name the same file: same device and inode when both exist, else the same
// absolute, normalised path with symlinks of existing parts resolved.
bool same_file(const std::string& a, const std::string& b);

// Makes `tmp` durable and moves it to `path`: fsync(tmp), then rename (replace) or
// renameat2(RENAME_NOREPLACE) (no replace; OutputExistsError if `path` exists, `tmp` left for
// the caller to remove), then fsync of the directory.
void commit_file(const std::string& tmp, const std::string& path, bool replace);

// --- directories pipewalker owns ---------------------------------------------------------------

// Name of the marker file in every directory pipewalker creates.
inline constexpr std::string_view kOwnedMarker = ".pipewalker-owned";

// Creates `dir` (and missing parents) with the marker file. `dir` must not exist.
void create_owned_directory(const std::string& dir);

// Whether `dir` is a directory pipewalker made: a real directory (never a symlink) holding the
// marker file as a regular file, the marker naming the directory's own inode (a marker copied
// into another directory does not make that one pipewalker's).
bool is_owned_directory(const std::string& dir);

// The names pipewalker writes in an owned directory: the marker, LOCK, MANIFEST(.tmp),
// chunk-NNNNNNNN.h5(.tmp), part-NNNNNNNN.h5. Nothing else in it is ever removed.
bool is_owned_entry_name(std::string_view name);

// A whole trajectories = "all" run writes its output in its chunk directory, as
// part-NNNNNNNN.h5 (NNNNNNNN: the run's number there), and its chunk files refer to the
// trajectory chunks in it; the file is moved to the output when complete.
std::string run_part_file_name(std::uint64_t run);
bool is_run_part_file_name(std::string_view name);
// The run number a part file's name gives (0: not a part file's name, or beyond 2^64).
std::uint64_t run_part_file_number(std::string_view name);
// Removes `dir`/`name` if it is a part file: a part file's name, a regular file (a link, or
// what it points to, is left). Errors are ignored: a part file left is only untidy.
void remove_run_part_file(const std::string& dir, const std::string& name);

// Throws InputError unless `dir` is a directory pipewalker created: "'DIR' was not made by
// pipewalker (...): refusing to ACTION it; ...", or "'DIR' is a symlink (to ...)".
void require_owned_directory(const std::string& dir, std::string_view action);

// Removes the entries pipewalker wrote in an owned `dir` (is_owned_entry_name, regular files),
// except the marker and those named in `keep`; returns the names of the others, left in place.
std::vector<std::string> empty_owned_directory(const std::string& dir, const std::vector<std::string>& keep = {});

// Removes an owned `dir`: its pipewalker entries, then the directory. Where other files are in
// it they are left, with the directory, and a std::runtime_error names them.
void remove_owned_directory(const std::string& dir);

// --- partial files ---------------------------------------------------------------------------

// This host's name as part-file names carry it (gethostname; characters other than letters,
// digits, '.', '-', '_' as '_'; "unknown" when there is none).
std::string this_host();

// The partial file of this process for `output`: OUTPUT.part-<host>-<pid>.
std::string part_file_path(const std::string& output);

// Removes OUTPUT.part-HOST-PID files of this host whose process PID no longer exists; never a
// live process's, never another host's. Part files of older versions, OUTPUT.part-PID (no host),
// are taken as this host's. Returns the paths removed.
std::vector<std::string> remove_stale_part_files(const std::string& output);

}  // namespace pw
