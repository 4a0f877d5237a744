pipewalker_add_test(core_tests
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/kinematics_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/gait_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reactions_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/leg_dynamics_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/drive_limits_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/speed_limit_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/paper_tables_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/speed_regression_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/parameters_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/body_frame_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/limit_use_test.cpp
  LIBS pipewalker::core)
target_sources(core_tests PRIVATE ${CMAKE_CURRENT_LIST_DIR}/speed_honesty_test.cpp)

# The executable's refusals (exit 2, naming the key): needs the CLI.
if(TARGET pipewalker)
  pipewalker_add_test(honest_cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/honest_cli_test.cpp
    LIBS pipewalker::core)
  add_dependencies(honest_cli_tests pipewalker)
endif()
