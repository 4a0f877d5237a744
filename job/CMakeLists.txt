# pipewalker::job — the job's description: the design and the studies to run on it (job/job.hpp).
# Plain data below io/ (which parses and writes it) and above core/.
file(GLOB job_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_job ${job_sources})
add_library(pipewalker::job ALIAS pipewalker_job)
target_link_libraries(pipewalker_job PUBLIC pipewalker::core PRIVATE pipewalker::warnings)

# Installed: the library and its headers (include/pipewalker/job/), in the package config.
pipewalker_install_library(pipewalker_job job)
