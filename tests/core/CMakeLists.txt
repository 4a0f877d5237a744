# core: each physics concept against an independent computation, known answers, and the paper's
# tables (tests/data/).
pipewalker_add_test(core_tests
  SOURCES
    kinematics_test.cpp
    gait_test.cpp
    reactions_test.cpp
    leg_dynamics_test.cpp
    drive_limits_test.cpp
    speed_limit_test.cpp
    speed_honesty_test.cpp
    paper_tables_test.cpp
    speed_regression_test.cpp
    parameters_test.cpp
    body_frame_test.cpp
    limit_use_test.cpp
    speed_steps_test.cpp
    polynomial_test.cpp
    envelope_roots_test.cpp
    kinematic_pass_test.cpp
    sample_statics_test.cpp
    speed_screen_test.cpp
    speed_solve_test.cpp
    minmax_solve_test.cpp
    speed_margins_test.cpp
    speed_scan_test.cpp
    scaled_step_test.cpp
  LIBS pipewalker::core Eigen3::Eigen)
