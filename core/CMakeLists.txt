# pipewalker::core — the physics. No TBB, no HDF5, no I/O.
add_library(pipewalker_core
  parameters.cpp
  model.cpp
  kinematics.cpp
  gait.cpp
  leg_dynamics.cpp
  reactions.cpp
  drive_limits.cpp
  step.cpp
  speed_limit.cpp
  polynomial.cpp
  body_frame.cpp
  limit_use.cpp
)
add_library(pipewalker::core ALIAS pipewalker_core)
target_include_directories(pipewalker_core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(pipewalker_core PUBLIC cxx_std_20)
target_link_libraries(pipewalker_core PRIVATE pipewalker::warnings)
target_compile_definitions(pipewalker_core PUBLIC PIPEWALKER_VERSION="${PIPEWALKER_VERSION_STRING}")
