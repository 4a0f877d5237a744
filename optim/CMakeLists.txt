find_package(Pagmo REQUIRED)  # pagmo2: NSGA-II, MOEA/D, NSPSO, hypervolume (optim/pareto_adapter.cpp)
# pipewalker::optim — refinement of V_exact with NLopt's derivative-free solvers.
add_library(pipewalker_optim
  objective.cpp
  speed_objective.cpp
  nlopt_adapter.cpp
  refine.cpp
  goal.cpp
  pareto_adapter.cpp
)
add_library(pipewalker::optim ALIAS pipewalker_optim)
target_include_directories(pipewalker_optim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pipewalker>)
target_link_libraries(pipewalker_optim PUBLIC pipewalker::job pipewalker::expr pipewalker::core PRIVATE NLopt::nlopt Pagmo::pagmo TBB::tbb pipewalker::warnings)

# Installed: the library and its headers (include/pipewalker/optim/), in the package config.
pipewalker_install_library(pipewalker_optim optim)
