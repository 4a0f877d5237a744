# The `pipewalker` executable: main.cpp plus one cmd_<name>.cpp per subcommand (self-registering),
# on the application layer (app/) it shares with the Python module.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(pipewalker main.cpp interrupted.cpp ${command_sources})
target_link_libraries(pipewalker PRIVATE pipewalker::app CLI11::CLI11 nlohmann_json::nlohmann_json pipewalker::warnings)
set_target_properties(pipewalker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
