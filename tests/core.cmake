pipewalker_add_test(core_tests
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/kinematics_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/gait_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reactions_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/leg_dynamics_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/drive_limits_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/speed_limit_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/paper_tables_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/parameters_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/body_frame_test.cpp
    ${CMAKE_CURRENT_LIST_DIR}/limit_use_test.cpp
  LIBS pipewalker::core)
