# The `pipewalker` executable: main.cpp plus one cmd_<name>.cpp per subcommand (self-registering).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(pipewalker main.cpp ${command_sources})
target_link_libraries(pipewalker PRIVATE pipewalker::io pipewalker::core CLI11::CLI11 nlohmann_json::nlohmann_json
                      pipewalker::warnings)
foreach(lib pipewalker::sweep pipewalker::optim)
  if(TARGET ${lib})
    target_link_libraries(pipewalker PRIVATE ${lib})
  endif()
endforeach()
set_target_properties(pipewalker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
