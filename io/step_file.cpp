// pipewalker/io/step_file.cpp — HDF5 writers shared by the commands; layout in io/HDF5_LAYOUT.md.
#include "io/step_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include "io/file_attributes.hpp"
#include "io/output_safety.hpp"
#include "io/sweep_fields.hpp"

namespace pw {

// --- design and step ------------------------------------------------------------------------------

void write_design_attributes(hid_t object, const Model& model) { write_attributes(object, design_attributes(model)); }

hid_t StepScales::of(std::string_view dim) const {
  if (dim == "sample") return sample;
  if (dim == "leg") return leg;
  if (dim == "joint") return joint;
  if (dim == "axis") return axis;
  if (dim == "component") return component;
  throw std::logic_error("no step scale " + std::string(dim));
}

std::vector<StepCoordinate> step_coordinates(int n_samples) {
  auto labels = [](const auto& arr) { return std::vector<std::string>(std::begin(arr), std::end(arr)); };
  std::vector<std::int32_t> sample(static_cast<std::size_t>(n_samples)), legs(static_cast<std::size_t>(kLegs));
  std::iota(sample.begin(), sample.end(), 0);
  std::iota(legs.begin(), legs.end(), 1);
  return {{"sample", sample, {}, "1", "sample n = 0..samples, t = n T / samples"},
          {"leg", legs, {}, "1", "leg number 1..8"},
          {"joint", {}, labels(kJointLabels), "1", "joint: hip (q1), knee (q2)"},
          {"axis", {}, labels(kAxisLabels), "1", "leg-frame axis: x_i, y_i"},
          {"component", {}, labels(kComponentLabels), "1",
           "reaction component: F (along x_i), N (along y_i), Phi (along z_i)"}};
}

StepScales write_step_scales(hid_t loc, int n_samples) {
  StepScales s;
  h5::Handle* to[] = {&s.sample, &s.leg, &s.joint, &s.axis, &s.component};
  const std::vector<StepCoordinate> coords = step_coordinates(n_samples);
  for (std::size_t i = 0; i < coords.size(); ++i) {
    const StepCoordinate& c = coords[i];
    *to[i] = c.labels.empty() ? h5::write_coordinate<std::int32_t>(loc, c.name, c.numbers, c.units, c.long_name)
                              : h5::write_string_coordinate(loc, c.name, c.labels, c.long_name);
  }
  return s;
}

void write_step(hid_t group, const Model& model, const StepTrajectory& step) {
  const int n = step.n_samples;
  const StepScales scales = write_step_scales(group, n);
#define PW_X(name, type, dims, units, long_name)                                                              \
  {                                                                                                          \
    const StepArrayInfo info{#name, #type, dims, units, long_name};                                          \
    std::vector<hsize_t> shape;                                                                              \
    std::size_t count = 1;                                                                                   \
    for (auto d : step_array_shape(info, n)) {                                                               \
      shape.push_back(d);                                                                                    \
      count *= d;                                                                                            \
    }                                                                                                        \
    if (step.name.size() != count)                                                                           \
      throw std::logic_error("write_step: " #name " does not match n_samples = " + std::to_string(n));      \
    h5::Handle ds = h5::write_dataset<type>(group, #name, shape, reinterpret_cast<const type*>(step.name.data()), \
                                            units, long_name);                                               \
    const auto dn = split_words(dims);                                                                       \
    for (unsigned k = 0; k < dn.size(); ++k) h5::attach(ds, scales.of(dn[k]), k);                            \
    write_attributes(ds, step_array_attributes(info));                                                       \
  }
  PW_STEP_ARRAYS(PW_X)
#undef PW_X
  write_attributes(group, step_attributes(model, step));
}

// --- file -----------------------------------------------------------------------------------------

void write_common_attributes(hid_t file, std::string_view kind, const Job& job, std::string_view instruction_set,
                             const JobFingerprint* fingerprint) {
  write_attributes(file, common_attributes(kind, job, instruction_set, fingerprint));
}

namespace {
// The OS's reason when HDF5 gave none (a write through its caches fails without errno): the file
// system of `path` full says so.
std::string probe_os_reason(const std::string& path) {
  struct statvfs v {};
  const std::string dir = std::filesystem::path(path).parent_path().empty()
                              ? std::string(".")
                              : std::filesystem::path(path).parent_path().string();
  if (::statvfs(dir.c_str(), &v) == 0 && (v.f_bavail == 0 || v.f_favail == 0)) return std::strerror(ENOSPC);
  return "";
}
}  // namespace

void throw_write_error(const std::string& path, const h5::H5Error& e) {
  if (!e.os_reason().empty()) throw WriteError("cannot write '" + path + "': " + e.os_reason());
  if (const std::string why = probe_os_reason(path); !why.empty())
    throw WriteError("cannot write '" + path + "': " + why + " (" + e.what() + ")");
  throw WriteError("cannot write '" + path + "': " + e.what());
}

namespace {
// The partial file being written, for the signal handler below (one writer at a time).
char g_part_path[4096];

extern "C" void remove_part_and_reraise(int sig) {
  ::unlink(g_part_path);  // async-signal-safe
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

// While a partial file exists, Ctrl-C or SIGTERM would leave it behind under the default
// disposition: remove it, then die of the signal as before. Callers with handlers of their own
// (a sweep stops gracefully) are left alone.
class PartFileGuard {
 public:
  explicit PartFileGuard(const std::string& part) {
    if (part.size() >= sizeof g_part_path) return;
    std::snprintf(g_part_path, sizeof g_part_path, "%s", part.c_str());
    for (int i = 0; i < 2; ++i) {
      struct sigaction old {};
      sigaction(kSignals[i], nullptr, &old);
      if (old.sa_handler != SIG_DFL) continue;
      struct sigaction sa {};
      sa.sa_handler = remove_part_and_reraise;
      sigemptyset(&sa.sa_mask);
      sigaction(kSignals[i], &sa, &old_[i]);
      installed_[i] = true;
    }
  }
  ~PartFileGuard() {
    for (int i = 0; i < 2; ++i)
      if (installed_[i]) sigaction(kSignals[i], &old_[i], nullptr);
  }
  PartFileGuard(const PartFileGuard&) = delete;
  PartFileGuard& operator=(const PartFileGuard&) = delete;

 private:
  static constexpr int kSignals[2] = {SIGINT, SIGTERM};
  struct sigaction old_[2] {};
  bool installed_[2] = {false, false};
};
}  // namespace

struct PartFile::Impl {
  std::string path, part;
  bool force = false;
  std::unique_ptr<PartFileGuard> guard;
  h5::Handle file;
  bool open = false;  // the partial file exists (removed by the destructor)
  bool keep = false;  // ... unless kept

  void discard() {
    std::error_code ec;
    file.reset();
    if (!keep) std::filesystem::remove(part, ec);
    open = false;
  }
};

PartFile::PartFile(const std::string& path, bool force) : PartFile(path, force, "", false) {}

PartFile::PartFile(const std::string& path, bool force, const std::string& part, bool keep) : impl_(new Impl) {
  namespace fs = std::filesystem;
  auto& I = *impl_;
  I.path = path;
  I.force = force;
  std::error_code ec;
  try {
    if (fs::exists(path, ec) && !force) throw InputError("output '" + path + "' exists; use --force to overwrite");
    fs::path parent = fs::path(path).parent_path();
    if (!parent.empty() && !fs::exists(parent, ec)) {
      fs::create_directories(parent, ec);
      if (ec) throw InputError("cannot create directory '" + parent.string() + "' for output '" + path + "': " + ec.message());
    }
    I.part = part.empty() ? part_file_path(path) : part;
    I.keep = keep;
    if (!keep) I.guard = std::make_unique<PartFileGuard>(I.part);
    if (keep && fs::exists(fs::symlink_status(I.part, ec))) throw std::logic_error("part file '" + I.part + "' exists");
    try {
      I.open = true;
      I.file = h5::create_file(I.part);
    } catch (const h5::H5Error& e) {  // the directory was checked writable: a full disk, a quota, I/O (exit 1)
      I.discard();                    // HDF5 may have left it, empty
      throw_write_error(I.part, e);
    }
  } catch (...) {
    delete impl_;
    throw;
  }
}

PartFile::~PartFile() {
  if (impl_->open) impl_->discard();
  delete impl_;
}

// Runs `step` on the open partial file; if it throws, the partial file goes and an HDF5 error
// becomes a WriteError naming the output.
template <class F>
void PartFile::guarded(const char* what, F&& step) {
  auto& I = *impl_;
  if (!I.open) throw std::logic_error(std::string("PartFile::") + what + " after commit or failure");
  try {
    step(I);
  } catch (const h5::H5Error& e) {
    I.discard();
    throw_write_error(I.path, e);
  } catch (...) {
    I.discard();
    throw;
  }
}

void PartFile::write(const std::function<void(hid_t)>& fill) {
  guarded("write", [&](Impl& I) { fill(I.file); });
}

void PartFile::start_writeback() {
  auto& I = *impl_;
  if (!I.open) return;
  void* handle = nullptr;  // the sec2 driver's file descriptor
  if (H5Fget_vfd_handle(I.file, H5P_DEFAULT, &handle) < 0 || !handle) {
    H5Eclear2(H5E_DEFAULT);
    return;  // only an early start: commit's fsync makes the file durable in any case
  }
  ::sync_file_range(*static_cast<int*>(handle), 0, 0, SYNC_FILE_RANGE_WRITE);
}

void PartFile::sync_data() {
  guarded("sync_data", [](Impl& I) {
    void* handle = nullptr;  // the sec2 driver's file descriptor
    if (H5Fget_vfd_handle(I.file, H5P_DEFAULT, &handle) < 0 || !handle) h5::fail("get the file's descriptor");
    if (::fdatasync(*static_cast<int*>(handle)) != 0) throw WriteError("cannot write '" + I.part + "': " + std::strerror(errno));
  });
}

const std::string& PartFile::part_path() const { return impl_->part; }

void PartFile::commit() {
  guarded("commit", [](Impl& I) {
    h5::close_file(I.file, I.part);        // a failed close: the file is incomplete, never committed
    commit_file(I.part, I.path, I.force);  // no replace without --force: of two writers one wins
    I.open = false;
  });
}

void write_file_atomically(const std::string& path, bool force, const std::function<void(hid_t)>& fill) {
  PartFile f(path, force);
  f.write(fill);
  f.commit();
}

void write_step_file(const std::string& path, bool force, const Job& job, const Model& model, const StepTrajectory& step) {
  write_file_atomically(path, force, [&](hid_t file) {
    write_common_attributes(file, "step", job);
    write_step(file, model, step);
  });
}

}  // namespace pw
