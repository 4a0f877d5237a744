# pipewalker::optim — refinement of V_exact with NLopt's derivative-free solvers, and trade-off
# fronts with pagmo2 (through its module, below).
add_library(pipewalker_optim
  objective.cpp
  speed_objective.cpp
  nlopt_adapter.cpp
  refine.cpp
  goal.cpp
  pareto_loader.cpp
)
add_library(pipewalker::optim ALIAS pipewalker_optim)
target_include_directories(pipewalker_optim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pipewalker>)
target_link_libraries(pipewalker_optim PUBLIC pipewalker::job pipewalker::expr pipewalker::core
                      PRIVATE NLopt::nlopt TBB::tbb ${CMAKE_DL_LIBS} pipewalker::warnings)
# Where the loader looks for the module (optim/pareto_loader.cpp): LIBDIR/pipewalker/ relative to
# the executable's bin/, and under the configured prefix.
target_compile_definitions(pipewalker_optim PRIVATE PIPEWALKER_INSTALL_LIBDIR="${CMAKE_INSTALL_LIBDIR}"
                           PIPEWALKER_INSTALL_FULL_LIBDIR="${CMAKE_INSTALL_FULL_LIBDIR}")

# The pagmo2 module (optim/pareto_module.hpp): optim/pareto_adapter.cpp alone with pagmo2, loaded
# on first use, so that no other process pays pagmo's 60-70 ms of static initialisation. Built
# into LIBDIR/pipewalker/ of the build tree (bin/../LIBDIR/pipewalker, as installed) and copied
# next to the Python module (python/CMakeLists.txt). It exports its entry alone.
find_package(Pagmo REQUIRED)  # pagmo2: NSGA-II, MOEA/D, NSPSO, hypervolume
add_library(pipewalker_pagmo MODULE pareto_adapter.cpp)
target_link_libraries(pipewalker_pagmo PRIVATE pipewalker::job Pagmo::pagmo pipewalker::warnings)
target_link_options(pipewalker_pagmo PRIVATE -Wl,--exclude-libs,ALL -Wl,-Bsymbolic -Wl,--no-undefined)
set_target_properties(pipewalker_pagmo PROPERTIES
  PREFIX lib OUTPUT_NAME pipewalker_pagmo
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/pipewalker)
install(TARGETS pipewalker_pagmo LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/pipewalker COMPONENT runtime)

# Installed: the library and its headers (include/pipewalker/optim/), in the package config.
pipewalker_install_library(pipewalker_optim optim)
