# pipewalker::sweep — grids and sampled sets of designs evaluated in parallel (oneTBB), chunked,
# resumable; sampling (Boost.Random) and sensitivity analysis.
file(GLOB sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_sweep ${sweep_sources})
add_library(pipewalker::sweep ALIAS pipewalker_sweep)
target_link_libraries(pipewalker_sweep
  PUBLIC pipewalker::core pipewalker::io TBB::tbb Boost::headers
  PRIVATE pipewalker::warnings)

# Installed: the library and its headers (include/pipewalker/sweep/), in the package config.
pipewalker_install_library(pipewalker_sweep sweep)
