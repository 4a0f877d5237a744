// pipewalker/optim/pareto_loader.cpp — evolve_front, nondomination_ranks and hypervolume_of of
// optim/pareto_adapter.hpp, by the pagmo2 module loaded on first use (optim/pareto_module.hpp).
//
// Where the module is looked for, in order (the first file that exists is loaded):
//   1. $PIPEWALKER_PAGMO_MODULE, if set: that file and no other;
//   2. next to the program or library holding this code (the Python package: pipewalker/_core
//      and the module side by side);
//   3. ../LIBDIR/pipewalker/ from there (the executable: bin/pipewalker and lib/pipewalker/, in
//      the build tree as in an install);
//   4. LIBDIR/pipewalker/ of the configured install prefix (programs of their own linking the
//      installed libraries).
// A module that cannot be found or loaded, or of another pipewalker version, is an error naming
// what was tried (std::runtime_error); the load is tried once per process.
#include <dlfcn.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "optim/pareto_adapter.hpp"
#include "optim/pareto_module.hpp"

namespace pw::optim {
namespace {
namespace fs = std::filesystem;

// Directories of this process's executable and of the object this function is in.
std::vector<fs::path> own_directories() {
  std::vector<fs::path> dirs;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&own_directories), &info) != 0 && info.dli_fname &&
      std::string(info.dli_fname).find('/') != std::string::npos) {
    std::error_code ec;
    const fs::path p = fs::canonical(info.dli_fname, ec);
    if (!ec) dirs.push_back(p.parent_path());
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && (dirs.empty() || exe.parent_path() != dirs.front())) dirs.push_back(exe.parent_path());
  return dirs;
}

std::vector<fs::path> candidates() {
  if (const char* file = std::getenv(kParetoModuleVariable); file && *file) return {fs::path(file)};
  std::vector<fs::path> out;
  for (const fs::path& d : own_directories()) {
    out.push_back(d / kParetoModuleFile);
    out.push_back(d / ".." / PIPEWALKER_INSTALL_LIBDIR / "pipewalker" / kParetoModuleFile);
  }
  out.push_back(fs::path(PIPEWALKER_INSTALL_FULL_LIBDIR) / "pipewalker" / kParetoModuleFile);
  return out;
}

struct Loaded {
  const ParetoModule* module = nullptr;
  std::string error;
};

Loaded load() {
  Loaded r;
  std::string tried;
  for (const fs::path& p : candidates()) {
    tried += (tried.empty() ? "" : ", ") + p.lexically_normal().string();
    std::error_code ec;
    if (!fs::exists(p, ec)) continue;
    void* handle = ::dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      r.error = std::string("cannot load the pagmo2 module: ") + ::dlerror();
      return r;
    }
    using Entry = const ParetoModule* (*)();
    const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kParetoModuleEntry));
    const ParetoModule* m = entry ? entry() : nullptr;
    if (!m) {
      r.error = "the pagmo2 module '" + p.string() + "' has no entry " + kParetoModuleEntry;
      return r;
    }
    if (std::string(m->pipewalker_version) != PIPEWALKER_VERSION) {
      r.error = "the pagmo2 module '" + p.string() + "' is of pipewalker " + m->pipewalker_version + ", this is pipewalker " +
                PIPEWALKER_VERSION + ": install them together";
      return r;
    }
    r.module = m;  // the handle stays open for the process's life
    return r;
  }
  r.error = std::string("cannot find the pagmo2 module ") + kParetoModuleFile + " (looked for " + tried + "); set " +
            kParetoModuleVariable + " to its path";
  return r;
}

const ParetoModule& module() {
  static std::once_flag once;
  static Loaded loaded;
  std::call_once(once, [] { loaded = load(); });
  if (!loaded.module) throw std::runtime_error(loaded.error);
  return *loaded.module;
}

}  // namespace

ParetoResult evolve_front(MultiObjective& problem, const ParetoOptions& options, const ParetoHooks& hooks,
                          const std::string& resume, ParetoState history) {
  return module().evolve_front(problem, options, hooks, resume, std::move(history));
}

std::vector<std::int32_t> nondomination_ranks(std::span<const double> points, std::size_t m) {
  return module().nondomination_ranks(points, m);
}

double hypervolume_of(std::span<const double> points, std::size_t m, std::span<const double> reference) {
  return module().hypervolume_of(points, m, reference);
}

}  // namespace pw::optim
