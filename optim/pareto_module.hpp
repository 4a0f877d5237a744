// pipewalker/optim/pareto_module.hpp — the pagmo2 module's entry point (private to optim).
//
// pagmo2's shared library initialises about 10 MB of static tables when it is loaded: 60-70 ms of
// every process start, pareto or not (perf: libpagmo's initialisers, copies and page faults). So
// optim/pareto_adapter.cpp, the only code that uses pagmo, is built as a module of its own,
// libpipewalker_pagmo.so, and optim/pareto_loader.cpp loads it (dlopen) on the first call of
// evolve_front, nondomination_ranks or hypervolume_of: only `pareto` pays for pagmo.
//
// The module exports one C function returning this table; the loader checks that it was built by
// the same pipewalker version.
#pragma once

#include "optim/pareto_adapter.hpp"

namespace pw::optim {

struct ParetoModule {
  const char* pipewalker_version;  // the module's PIPEWALKER_VERSION
  ParetoResult (*evolve_front)(MultiObjective&, const ParetoOptions&, const ParetoHooks&, const std::string&, ParetoState);
  std::vector<std::int32_t> (*nondomination_ranks)(std::span<const double>, std::size_t);
  double (*hypervolume_of)(std::span<const double>, std::size_t, std::span<const double>);
};

inline constexpr const char* kParetoModuleFile = "libpipewalker_pagmo.so";
inline constexpr const char* kParetoModuleEntry = "pipewalker_pareto_module";
// Environment variable naming the module file itself (instead of the search: pareto_loader.cpp).
inline constexpr const char* kParetoModuleVariable = "PIPEWALKER_PAGMO_MODULE";

}  // namespace pw::optim

extern "C" const pw::optim::ParetoModule* pipewalker_pareto_module();
