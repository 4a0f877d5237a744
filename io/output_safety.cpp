// pipewalker/io/output_safety.cpp — see io/output_safety.hpp.
#include "io/output_safety.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

namespace pw {
namespace fs = std::filesystem;

namespace {

std::string os_error(int err) { return std::strerror(err); }

// fsync of a file or directory; the OS's error as a message, empty on success.
std::string fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return os_error(errno);
  std::string why;
  if (::fsync(fd) != 0 && errno != EINVAL) why = os_error(errno);  // EINVAL: no fsync on this fs
  ::close(fd);
  return why;
}

std::string directory_of(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

[[noreturn]] void refuse_exists(const std::string& path) {
  throw OutputExistsError("output '" + path +
                          "' appeared while this run was writing it (another pipewalker run?): it was not "
                          "replaced; use --force to overwrite");
}

}  // namespace

bool same_file(const std::string& a, const std::string& b) {
  struct stat sa {}, sb {};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0) return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ea, eb;
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  return !ea && !eb && ca == cb;
}

void check_output_path(const std::string& output, const std::vector<InputFile>& inputs, std::string_view what) {
  const std::string w(what);
  if (output.empty()) throw InputError(w + ": expected a file name, got an empty string");
  if (output.back() == '/')
    throw InputError(w + " '" + output + "' names a directory (it ends in '/'): give a file name, e.g. '" + output +
                     "result.h5'");
  std::error_code ec;
  if (fs::is_directory(output, ec))
    throw InputError(w + " '" + output + "' is a directory: give a file name, e.g. '" +
                     (fs::path(output) / "result.h5").string() + "'");
  for (const auto& in : inputs)
    if (!in.path.empty() && same_file(output, in.path))
      throw InputError(w + " '" + output + "' is the " + in.what + " '" + in.path +
                       "' of this run: refusing to overwrite an input, with or without --force; choose another output");
  // A symlink (dangling or not): the final rename would replace the link, never write its target.
  if (fs::is_symlink(output, ec)) {
    const fs::path target = fs::read_symlink(output, ec);
    throw InputError(w + " '" + output + "' is a symlink (to '" + target.string() + "'" +
                     (fs::exists(output, ec) ? "" : ", which does not exist") +
                     "): pipewalker writes a new file and renames it into place, which would replace the link, not "
                     "write its target; give the path itself with -o");
  }
  // The directory the file goes into, or its nearest existing ancestor when it is to be made.
  fs::path dir = fs::path(directory_of(output));
  while (!fs::exists(dir, ec) && dir.has_parent_path() && dir.parent_path() != dir) dir = dir.parent_path();
  if (!fs::exists(dir, ec)) dir = ".";
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0)
    throw InputError("cannot write " + w + " '" + output + "': '" + dir.string() + "': " + os_error(errno));
  if (!S_ISDIR(st.st_mode))
    throw InputError("cannot write " + w + " '" + output + "': '" + dir.string() + "': " + os_error(ENOTDIR));
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError("cannot write " + w + " '" + output + "': directory '" + dir.string() + "': " + os_error(errno));
}

void commit_file(const std::string& tmp, const std::string& path, bool replace) {
  if (auto why = fsync_path(tmp, false); !why.empty())
    throw std::runtime_error("cannot write '" + tmp + "': " + why);
  if (replace) {
    if (::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + os_error(errno));
  } else if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, path.c_str(), RENAME_NOREPLACE) != 0) {
    const int err = errno;
    if (err == EEXIST) refuse_exists(path);
    if (err != EINVAL && err != ENOSYS && err != ENOTSUP)
      throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "': " + os_error(err));
    // No RENAME_NOREPLACE on this file system: link() fails with EEXIST just as atomically.
    if (::link(tmp.c_str(), path.c_str()) != 0) {
      const int lerr = errno;
      if (lerr == EEXIST) refuse_exists(path);
      throw std::runtime_error("cannot move '" + tmp + "' to '" + path + "': " + os_error(lerr));
    }
    ::unlink(tmp.c_str());
  }
  if (auto why = fsync_path(directory_of(path), true); !why.empty())
    throw std::runtime_error("cannot write directory '" + directory_of(path) + "': " + why);
}

// --- owned directories ---------------------------------------------------------------------------

// Made under a temporary name with its marker, then renamed into place without replacing: another
// run never sees the directory without its marker.
void create_owned_directory(const std::string& dir) {
  std::error_code ec;
  const fs::path parent = fs::path(dir).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw InputError("cannot create directory '" + parent.string() + "': " + ec.message());
  }
  const std::string tmp = dir + ".new-" + this_host() + "-" + std::to_string(::getpid());  // never another host's
  fs::remove_all(tmp, ec);
  if (::mkdir(tmp.c_str(), 0777) != 0) throw InputError("cannot create directory '" + tmp + "': " + os_error(errno));
  try {
    const std::string marker = (fs::path(tmp) / kOwnedMarker).string();
    std::FILE* f = std::fopen(marker.c_str(), "w");
    if (!f) throw std::runtime_error("cannot create '" + marker + "': " + os_error(errno));
    struct stat st {};
    if (::lstat(tmp.c_str(), &st) != 0) throw std::runtime_error("cannot stat '" + tmp + "': " + os_error(errno));
    // The directory's own inode (kept by the rename): a marker copied into another directory
    // does not name that one.
    std::fprintf(f, "made by pipewalker %s (pid %ld); pipewalker empties and removes only directories holding this file\n"
                 "directory inode %llu\n",
                 PIPEWALKER_VERSION, static_cast<long>(::getpid()), static_cast<unsigned long long>(st.st_ino));
    if (std::fclose(f) != 0) throw std::runtime_error("cannot write '" + marker + "': " + os_error(errno));
    if (auto why = fsync_path(marker, false); !why.empty()) throw std::runtime_error("cannot write '" + marker + "': " + why);
    int r = ::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, dir.c_str(), RENAME_NOREPLACE);
    if (r != 0 && (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP)) {
      // No RENAME_NOREPLACE here (NFS): rename() still refuses a non-empty directory.
      errno = EEXIST;
      r = fs::exists(fs::symlink_status(dir, ec)) ? -1 : ::rename(tmp.c_str(), dir.c_str());
    }
    if (r != 0) {
      const int err = errno;
      if (err == EEXIST || err == ENOTEMPTY) throw InputError("'" + dir + "' exists already (another run?)");
      throw InputError("cannot create directory '" + dir + "': " + os_error(err));
    }
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fsync_path(parent.empty() ? "." : parent.string(), true);
}

namespace {

// Why `dir` is not a directory pipewalker made, or "" when it is: a real directory (not a
// symlink) holding the marker as a regular file that names the directory's own inode.
std::string not_owned_because(const std::string& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return "does not exist";
  if (S_ISLNK(st.st_mode)) {
    std::error_code ec;
    return "is a symlink (to '" + fs::read_symlink(dir, ec).string() +
           "'): pipewalker works only in a directory it made itself";
  }
  if (!S_ISDIR(st.st_mode)) return "is not a directory";
  const std::string marker = (fs::path(dir) / kOwnedMarker).string();
  struct stat ms {};
  if (::lstat(marker.c_str(), &ms) != 0 || !S_ISREG(ms.st_mode))
    return "was not made by pipewalker (it holds no " + std::string(kOwnedMarker) + " file)";
  std::FILE* f = std::fopen(marker.c_str(), "r");
  std::string text;
  if (f) {
    char buf[512];
    const std::size_t n = std::fread(buf, 1, sizeof buf, f);
    text.assign(buf, n);
    std::fclose(f);
  }
  const std::string line = "\ndirectory inode " + std::to_string(static_cast<unsigned long long>(st.st_ino)) + "\n";
  if (text.find(line) == std::string::npos)
    return "was not made by pipewalker (its " + std::string(kOwnedMarker) +
           " file does not name this directory: copied from another one, or made by an older pipewalker)";
  return "";
}

}  // namespace

bool is_owned_directory(const std::string& dir) { return not_owned_because(dir).empty(); }

namespace {
// `name` is PREFIX, 8 or more decimal digits, SUFFIX.
bool digits_between(std::string_view name, std::string_view prefix, std::string_view suffix) {
  if (name.size() < prefix.size() + suffix.size() + 8 || name.substr(0, prefix.size()) != prefix ||
      name.substr(name.size() - suffix.size()) != suffix)
    return false;
  const std::string_view mid = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  return mid.find_first_not_of("0123456789") == std::string_view::npos;
}
}  // namespace

bool is_run_part_file_name(std::string_view name) { return digits_between(name, "part-", ".h5"); }

std::uint64_t run_part_file_number(std::string_view name) {
  if (!is_run_part_file_name(name)) return 0;
  const std::string_view digits = name.substr(5, name.size() - 5 - 3);  // part-NNNNNNNN.h5
  std::uint64_t n = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
  return ec == std::errc() && end == digits.data() + digits.size() ? n : 0;
}

void remove_run_part_file(const std::string& dir, const std::string& name) {
  std::error_code ec;
  const fs::path p = fs::path(dir) / name;
  if (is_run_part_file_name(name) && fs::is_regular_file(fs::symlink_status(p, ec))) fs::remove(p, ec);
}

std::string run_part_file_name(std::uint64_t run) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "part-%08llu.h5", static_cast<unsigned long long>(run));
  return buf;
}

bool is_owned_entry_name(std::string_view name) {
  return name == kOwnedMarker || name == "LOCK" || name == "MANIFEST" || name == "MANIFEST.tmp" ||
         digits_between(name, "chunk-", ".h5") || digits_between(name, "chunk-", ".h5.tmp") || is_run_part_file_name(name);
}

void require_owned_directory(const std::string& dir, std::string_view action) {
  const std::string why = not_owned_because(dir);
  if (why.empty()) return;
  throw InputError("'" + dir + "' " + why + ": refusing to " + std::string(action) +
                   " it; move it away or choose another output with -o");
}

std::vector<std::string> empty_owned_directory(const std::string& dir, const std::vector<std::string>& keep) {
  require_owned_directory(dir, "empty");
  std::vector<std::string> foreign;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name == kOwnedMarker) continue;
    bool kept = false;
    for (const auto& k : keep) kept = kept || k == name;
    if (kept) continue;
    struct stat st {};
    // only what pipewalker writes: its names, as regular files (a symlink or directory is not its)
    if (is_owned_entry_name(name) && ::lstat(e.path().c_str(), &st) == 0 && S_ISREG(st.st_mode))
      fs::remove(e.path());
    else
      foreign.push_back(name);
  }
  std::sort(foreign.begin(), foreign.end());
  return foreign;
}

void remove_owned_directory(const std::string& dir) {
  const std::vector<std::string> foreign = empty_owned_directory(dir);
  if (!foreign.empty()) {
    std::string names;
    for (const auto& n : foreign) names += (names.empty() ? "" : ", ") + n;
    throw std::runtime_error("'" + dir + "' holds files pipewalker did not write (" + names + "): left in place");
  }
  fs::remove(fs::path(dir) / kOwnedMarker);  // the marker last: an interrupted removal stays recognisable
  fs::remove(dir);
}

// --- partial files -------------------------------------------------------------------------------

std::string this_host() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "unknown";
  std::string host = buf;
  for (char& ch : host)  // a file name on any file system: letters, digits, '.', '-', '_'
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-' && ch != '_') ch = '_';
  return host;
}

std::string part_file_path(const std::string& output) {
  return output + ".part-" + this_host() + "-" + std::to_string(::getpid());
}

namespace {
// The PID of a part-file suffix ("HOST-PID", or the old "PID" taken as this host's) when it is a
// part file of this host, else 0 (another host's, or not a part-file name).
long pid_of_this_host(const std::string& suffix, const std::string& host) {
  auto pid_of = [](const std::string& digits) -> long {
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos) return 0;
    return std::stol(digits);
  };
  const auto dash = suffix.rfind('-');
  if (dash == std::string::npos) return pid_of(suffix);  // old format: no host
  return suffix.compare(0, dash, host) == 0 && dash == host.size() ? pid_of(suffix.substr(dash + 1)) : 0;
}
}  // namespace

std::vector<std::string> remove_stale_part_files(const std::string& output) {
  std::vector<std::string> removed;
  const fs::path dir = directory_of(output);
  const std::string prefix = fs::path(output).filename().string() + ".part-";
  const std::string host = this_host();
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    // Only this host's PIDs can be asked about: another host's part file is never removed.
    const long pid = pid_of_this_host(name.substr(prefix.size()), host);
    if (pid <= 0 || pid == static_cast<long>(::getpid())) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to ask)
    std::error_code rec;
    const fs::path p = dir / name;
    if (fs::is_regular_file(fs::symlink_status(p, rec)) && fs::remove(p, rec)) removed.push_back(p.string());
  }
  return removed;
}

}  // namespace pw
