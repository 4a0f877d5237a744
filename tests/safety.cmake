# safety (issue 10): what pipewalker may write, replace and delete (io/output_safety), the
# resolved-job fingerprint (io/fingerprint), job-file messages; and the same end to end.
pipewalker_add_test(safety_tests
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/safety_test.cpp
  LIBS pipewalker::io)

if(TARGET pipewalker)
  pipewalker_add_test(safety_cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/safety_cli_test.cpp
    LIBS pipewalker::io nlohmann_json::nlohmann_json)
  add_dependencies(safety_cli_tests pipewalker)
endif()

if(TARGET pipewalker::sweep)
  pipewalker_add_test(safety_sweep_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/progress_test.cpp ${CMAKE_CURRENT_LIST_DIR}/manifest_test.cpp
    LIBS pipewalker::sweep)
endif()

if(TARGET pipewalker AND TARGET pipewalker::sweep)
  pipewalker_add_test(safety_resume_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/safety_resume_test.cpp
    LIBS pipewalker::core)
  add_dependencies(safety_resume_tests pipewalker)
endif()
