# io: job files and HDF5 output; cli: the executable end to end.
pipewalker_add_test(io_tests
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/job_file_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/step_file_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/study_spec_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/job_keys_test.cpp
  LIBS pipewalker::io)

if(TARGET pipewalker)
  pipewalker_add_test(cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/cli_test.cpp
    LIBS pipewalker::io nlohmann_json::nlohmann_json)
  add_dependencies(cli_tests pipewalker)
endif()
