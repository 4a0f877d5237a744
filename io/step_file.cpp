// pipewalker/io/step_file.cpp — HDF5 writers shared by the commands; layout in io/HDF5_LAYOUT.md.
#include "io/step_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <numeric>
#include <stdexcept>
#include <system_error>

#include <hdf5_hl.h>

#include "core/parameters.hpp"

namespace pw {

// --- types --------------------------------------------------------------------------------------

#define PW_H5_TYPE(T, FILE_TYPE, MEM_TYPE)                              \
  template <>                                                           \
  const H5::PredType& h5_file_type<T>() { return H5::PredType::FILE_TYPE; } \
  template <>                                                           \
  const H5::PredType& h5_mem_type<T>() { return H5::PredType::MEM_TYPE; }
PW_H5_TYPE(double, IEEE_F64LE, NATIVE_DOUBLE)
PW_H5_TYPE(float, IEEE_F32LE, NATIVE_FLOAT)
PW_H5_TYPE(std::int8_t, STD_I8LE, NATIVE_INT8)
PW_H5_TYPE(std::int16_t, STD_I16LE, NATIVE_INT16)
PW_H5_TYPE(std::int32_t, STD_I32LE, NATIVE_INT32)
PW_H5_TYPE(std::int64_t, STD_I64LE, NATIVE_INT64)
PW_H5_TYPE(std::uint8_t, STD_U8LE, NATIVE_UINT8)
PW_H5_TYPE(std::uint16_t, STD_U16LE, NATIVE_UINT16)
PW_H5_TYPE(std::uint32_t, STD_U32LE, NATIVE_UINT32)
PW_H5_TYPE(std::uint64_t, STD_U64LE, NATIVE_UINT64)
#undef PW_H5_TYPE

// --- attributes ---------------------------------------------------------------------------------

namespace {

H5::Attribute fresh_attribute(H5::H5Object& object, const std::string& name, const H5::DataType& type,
                              const H5::DataSpace& space) {
  if (object.attrExists(name)) object.removeAttr(name);
  return object.createAttribute(name, type, space);
}

H5::StrType utf8_string_type() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

}  // namespace

void set_string_attribute(H5::H5Object& object, const std::string& name, std::string_view value) {
  H5::StrType type = utf8_string_type();
  H5::Attribute attr = fresh_attribute(object, name, type, H5::DataSpace(H5S_SCALAR));
  attr.write(type, std::string(value));
}

void set_double_attribute(H5::H5Object& object, const std::string& name, double value) {
  H5::Attribute attr = fresh_attribute(object, name, H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR));
  attr.write(H5::PredType::NATIVE_DOUBLE, &value);
}

void set_int_attribute(H5::H5Object& object, const std::string& name, std::int64_t value) {
  H5::Attribute attr = fresh_attribute(object, name, H5::PredType::STD_I64LE, H5::DataSpace(H5S_SCALAR));
  attr.write(H5::PredType::NATIVE_INT64, &value);
}

void set_double_array_attribute(H5::H5Object& object, const std::string& name, std::span<const double> values) {
  hsize_t n = values.size();
  H5::Attribute attr = fresh_attribute(object, name, H5::PredType::IEEE_F64LE, H5::DataSpace(1, &n));
  attr.write(H5::PredType::NATIVE_DOUBLE, values.data());
}

void set_int_array_attribute(H5::H5Object& object, const std::string& name, std::span<const std::int64_t> values) {
  hsize_t n = values.size();
  H5::Attribute attr = fresh_attribute(object, name, H5::PredType::STD_I64LE, H5::DataSpace(1, &n));
  attr.write(H5::PredType::NATIVE_INT64, values.data());
}

// --- datasets and dimension scales ---------------------------------------------------------------

template <class T>
H5::DataSet write_dataset(H5::Group& group, const std::string& name, const std::vector<hsize_t>& dims,
                          const T* data, std::string_view units, std::string_view description,
                          const H5::DSetCreatPropList& plist) {
  H5::DataSpace space(static_cast<int>(dims.size()), dims.data());
  H5::DataSet ds = group.createDataSet(name, h5_file_type<T>(), space, plist);
  hsize_t count = std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<>());
  if (count > 0) ds.write(data, h5_mem_type<T>());
  set_string_attribute(ds, "units", units);
  set_string_attribute(ds, "description", description);
  return ds;
}

template <class T>
H5::DataSet write_coordinate(H5::Group& group, const std::string& name, std::span<const T> values,
                             std::string_view units, std::string_view description) {
  H5::DataSet ds = write_dataset<T>(group, name, {values.size()}, values.data(), units, description);
  if (H5DSset_scale(ds.getId(), name.c_str()) < 0)
    throw std::runtime_error("HDF5: cannot make '" + name + "' a dimension scale");
  return ds;
}

void attach_scale(const H5::DataSet& dataset, const H5::DataSet& scale, unsigned dim) {
  if (H5DSattach_scale(dataset.getId(), scale.getId(), dim) < 0)
    throw std::runtime_error("HDF5: cannot attach a dimension scale to dimension " + std::to_string(dim));
}

void attach_scales(const H5::DataSet& dataset, std::initializer_list<const H5::DataSet*> scales) {
  unsigned dim = 0;
  for (const H5::DataSet* s : scales) attach_scale(dataset, *s, dim++);
}

#define PW_H5_INSTANTIATE(T)                                                                        \
  template H5::DataSet write_dataset<T>(H5::Group&, const std::string&, const std::vector<hsize_t>&, \
                                        const T*, std::string_view, std::string_view,               \
                                        const H5::DSetCreatPropList&);                              \
  template H5::DataSet write_coordinate<T>(H5::Group&, const std::string&, std::span<const T>,      \
                                           std::string_view, std::string_view);
PW_H5_INSTANTIATE(double)
PW_H5_INSTANTIATE(float)
PW_H5_INSTANTIATE(std::int8_t)
PW_H5_INSTANTIATE(std::int16_t)
PW_H5_INSTANTIATE(std::int32_t)
PW_H5_INSTANTIATE(std::int64_t)
PW_H5_INSTANTIATE(std::uint8_t)
PW_H5_INSTANTIATE(std::uint16_t)
PW_H5_INSTANTIATE(std::uint32_t)
PW_H5_INSTANTIATE(std::uint64_t)
#undef PW_H5_INSTANTIATE

// --- design and step ------------------------------------------------------------------------------

void write_design_attributes(H5::H5Object& object, const Model& model) {
  const Design& d = model.design;
  for (const ParameterSpec& p : parameter_table()) {
    std::string key(p.key);
    std::vector<double> elements;
    for (int k = 0;; ++k) {  // a whole-array key ("gait.x2") has rows "gait.x2[k]"
      const ParameterSpec* e = find_parameter(key + "[" + std::to_string(k) + "]");
      if (!e) break;
      elements.push_back(e->get(d));
    }
    if (elements.empty()) set_double_attribute(object, "design." + key, p.get(d));
    else set_double_array_attribute(object, "design." + key, elements);
  }
  // Derived values (model.hpp): h = rho - d (3.1), the link-2 rod defaults, Delta (3.11).
  set_double_attribute(object, "design.h", model.h);
  set_double_attribute(object, "design.lift", model.lift);
  set_double_attribute(object, "design.a2", model.a2);
  set_double_attribute(object, "design.b2", model.b2);
  set_double_attribute(object, "design.I2", model.I2);
  set_string_attribute(object, "design.solver.kappa", d.solver.kappa == KappaRule::Quarter ? "quarter" : "minmax");
  set_string_attribute(object, "design.solver.mode", d.solver.mode == SpeedMode::Exact ? "exact" : "scan");
  set_string_attribute(object, "design.gait.lift_rule",
                       d.lift_rule == LiftRule::HalfMinClearance   ? "min"
                       : d.lift_rule == LiftRule::HalfMaxClearance ? "max"
                                                                   : "fixed");
}

void write_step(H5::Group& group, const Model& model, const StepTrajectory& step) {
  const auto n = static_cast<std::size_t>(step.n_samples);
  const std::size_t per_joint = n * kLegs * 2;
  if (step.t.size() != n || step.q.size() != per_joint || step.qdot.size() != per_joint ||
      step.qddot.size() != per_joint || step.torque.size() != per_joint || step.foot.size() != per_joint ||
      step.reaction.size() != n * kLegs * 3 || step.supporting.size() != n * kLegs)
    throw std::logic_error("write_step: trajectory arrays do not match n_samples = " + std::to_string(n));

  // Coordinates (dimension scales).
  std::vector<std::int32_t> sample(n);
  std::iota(sample.begin(), sample.end(), 0);
  const std::array<std::int32_t, kLegs> legs{1, 2, 3, 4, 5, 6, 7, 8};
  const std::array<std::int32_t, 2> two{0, 1};
  const std::array<std::int32_t, 3> three{0, 1, 2};
  H5::DataSet c_sample = write_coordinate<std::int32_t>(group, "sample", sample, "1", "sample n = 0..samples, t = n T / samples");
  H5::DataSet c_leg = write_coordinate<std::int32_t>(group, "leg", legs, "1", "leg number 1..8");
  H5::DataSet c_joint = write_coordinate<std::int32_t>(group, "joint", two, "1", "joint: 0 hip (q1), 1 knee (q2)");
  set_string_attribute(c_joint, "labels", "hip knee");
  H5::DataSet c_axis = write_coordinate<std::int32_t>(group, "axis", two, "1", "leg-frame axis: 0 x_i, 1 y_i");
  set_string_attribute(c_axis, "labels", "x y");
  H5::DataSet c_comp = write_coordinate<std::int32_t>(group, "component", three, "1",
                                                      "reaction component: 0 F (along x_i), 1 N (along y_i), 2 Phi (along z_i)");
  set_string_attribute(c_comp, "labels", "F N Phi");

  const hsize_t hn = n, hl = kLegs;
  auto joint_set = [&](const char* name, const std::vector<double>& v, const char* units, const char* desc) {
    H5::DataSet ds = write_dataset<double>(group, name, {hn, hl, 2}, v.data(), units, desc);
    attach_scales(ds, {&c_sample, &c_leg, &c_joint});
  };
  {
    H5::DataSet ds = write_dataset<double>(group, "t", {hn}, step.t.data(), "s", "time t = n T / samples");
    attach_scale(ds, c_sample, 0);
  }
  joint_set("q", step.q, "rad", "joint angles q1 (hip), q2 (knee, relative) (1.5)");
  joint_set("qdot", step.qdot, "rad/s", "joint angular velocities");
  joint_set("qddot", step.qddot, "rad/s^2", "joint angular accelerations");
  joint_set("torque", step.torque, "N m", "drive torques M1 (hip), M2 (knee) (2.16)");
  {
    H5::DataSet ds = write_dataset<double>(group, "foot", {hn, hl, 2}, step.foot.data(), "m",
                                           "foot position (x_i, y_i) in the leg frame (3.10), (3.11)");
    attach_scales(ds, {&c_sample, &c_leg, &c_axis});
  }
  {
    H5::DataSet ds = write_dataset<double>(group, "reaction", {hn, hl, 3}, step.reaction.data(), "N",
                                           "wall force (F, N, Phi) on the foot in the leg frame (4.9)-(4.22)");
    attach_scales(ds, {&c_sample, &c_leg, &c_comp});
  }
  {
    static_assert(sizeof(unsigned char) == sizeof(std::uint8_t));
    H5::DataSet ds = write_dataset<std::uint8_t>(group, "supporting", {hn, hl},
                                                 reinterpret_cast<const std::uint8_t*>(step.supporting.data()), "1",
                                                 "1 while the leg carries load (support phase), 0 while it swings");
    const std::array<std::int64_t, 2> flags{0, 1};
    set_int_array_attribute(ds, "flag_values", flags);
    set_string_attribute(ds, "flag_meanings", "swing support");
    attach_scales(ds, {&c_sample, &c_leg});
  }

  set_double_attribute(group, "speed", step.speed);
  set_double_attribute(group, "period", step.period);
  set_double_attribute(group, "step_length", model.design.s);
  write_design_attributes(group, model);
}

// --- file -----------------------------------------------------------------------------------------

void write_common_attributes(H5::H5File& file, std::string_view kind, const Job& job) {
  set_string_attribute(file, "pipewalker_version", PIPEWALKER_VERSION);
  set_string_attribute(file, "kind", kind);
  set_string_attribute(file, "job_text", job.text);
  set_string_attribute(file, "job_path", job.path);
  std::string overrides;
  for (std::size_t i = 0; i < job.overrides.size(); ++i) overrides += (i ? "\n" : "") + job.overrides[i];
  set_string_attribute(file, "job_overrides", overrides);
  char hex[32];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(job_fingerprint(job)));
  set_string_attribute(file, "job_fingerprint", hex);
  std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char iso[32];
  std::strftime(iso, sizeof iso, "%Y-%m-%dT%H:%M:%SZ", &utc);
  set_string_attribute(file, "created_utc", iso);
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

void write_file_atomically(const std::string& path, bool force, const std::function<void(H5::H5File&)>& fill) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec) && !force) throw InputError("output '" + path + "' exists; use --force to overwrite");
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty() && !fs::exists(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) throw InputError("cannot create directory '" + parent.string() + "' for output '" + path + "': " + ec.message());
  }
  const std::string part = path + ".part-" + std::to_string(::getpid());
  const PartFileGuard guard(part);
  H5::Exception::dontPrint();  // errors are reported through the exceptions below
  bool created = false;
  try {
    H5::H5File file = [&] {
      try {
        return H5::H5File(part, H5F_ACC_TRUNC);
      } catch (const H5::Exception& e) {
        throw InputError("cannot create output '" + part + "': " + e.getDetailMsg());
      }
    }();
    created = true;
    fill(file);
    file.close();
    commit_file(part, path);
  } catch (const H5::Exception& e) {
    if (created) fs::remove(part, ec);
    throw std::runtime_error("HDF5 error while writing '" + path + "': " + e.getFuncName() + ": " + e.getDetailMsg());
  } catch (...) {
    if (created) fs::remove(part, ec);
    throw;
  }
}

namespace {
void fsync_path(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}
}  // namespace

void commit_file(const std::string& tmp, const std::string& path) {
  fsync_path(tmp, false);
  std::filesystem::rename(tmp, path);
  const auto dir = std::filesystem::path(path).parent_path();
  fsync_path(dir.empty() ? "." : dir.string(), true);
}

void write_step_file(const std::string& path, bool force, const Job& job, const Model& model, const StepTrajectory& step) {
  write_file_atomically(path, force, [&](H5::H5File& file) {
    write_common_attributes(file, "step", job);
    write_step(file, model, step);
  });
}

}  // namespace pw
