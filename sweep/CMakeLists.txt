# pipewalker::sweep — grids of designs evaluated in parallel (oneTBB), chunked, resumable.
file(GLOB sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_sweep ${sweep_sources})
add_library(pipewalker::sweep ALIAS pipewalker_sweep)
target_link_libraries(pipewalker_sweep
  PUBLIC pipewalker::core pipewalker::io TBB::tbb
  PRIVATE pipewalker::warnings)
