# pipewalker::optim — refinement of V_exact with NLopt's derivative-free solvers.
add_library(pipewalker_optim
  objective.cpp
  speed_objective.cpp
  nlopt_adapter.cpp
  refine.cpp
  goal.cpp
)
add_library(pipewalker::optim ALIAS pipewalker_optim)
target_include_directories(pipewalker_optim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pipewalker_optim PUBLIC pipewalker::job pipewalker::expr pipewalker::core PRIVATE NLopt::nlopt TBB::tbb pipewalker::warnings)
