# pipewalker::commands — what the speed, simulate, sweep and optimize commands compute
# (cli/runs.hpp), shared by the executable and the Python module (python/).
add_library(pipewalker_commands STATIC run_speed.cpp run_simulate.cpp run_sweep.cpp run_optimize.cpp)
add_library(pipewalker::commands ALIAS pipewalker_commands)
set_target_properties(pipewalker_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(pipewalker_commands PUBLIC pipewalker::sweep pipewalker::io pipewalker::core pipewalker::optim
                      nlohmann_json::nlohmann_json PRIVATE pipewalker::warnings)

# The `pipewalker` executable: main.cpp plus one cmd_<name>.cpp per subcommand (self-registering).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(pipewalker main.cpp stop_signal.cpp ${command_sources})
target_link_libraries(pipewalker PRIVATE pipewalker::commands pipewalker::io pipewalker::core CLI11::CLI11
                      nlohmann_json::nlohmann_json
                      pipewalker::warnings)
foreach(lib pipewalker::sweep pipewalker::optim)
  if(TARGET ${lib})
    target_link_libraries(pipewalker PRIVATE ${lib})
  endif()
endforeach()
set_target_properties(pipewalker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
