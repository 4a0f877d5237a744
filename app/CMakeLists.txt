# pipewalker::app — the application layer: what each command computes apart from its command line
# (speed, simulate, sweep, optimize, the stop signal), shared by the executable (cli/) and the
# Python module (python/). Every app/*.cpp belongs to it.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_app STATIC ${app_sources})
add_library(pipewalker::app ALIAS pipewalker_app)
target_link_libraries(pipewalker_app PUBLIC pipewalker::sweep pipewalker::io pipewalker::core pipewalker::optim
                      nlohmann_json::nlohmann_json PRIVATE pipewalker::warnings)

# Installed: the library and its headers (include/pipewalker/app/), in the package config.
pipewalker_install_library(pipewalker_app app)
