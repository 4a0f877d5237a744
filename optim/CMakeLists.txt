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
target_include_directories(pipewalker_optim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pipewalker_optim PUBLIC pipewalker::job pipewalker::expr pipewalker::core PRIVATE NLopt::nlopt Pagmo::pagmo TBB::tbb pipewalker::warnings)
