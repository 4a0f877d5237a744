# sweep: grids and chunks, evaluation, sampling and the sensitivity estimators (known answers, no
# robot), progress lines, the chunk manifest.
pipewalker_add_test(sweep_tests
  SOURCES
    grid_test.cpp
    evaluate_test.cpp
    sampling_test.cpp
    sampled_set_test.cpp
    sensitivity_test.cpp
    distribution_test.cpp
    uncertainty_test.cpp
    progress_test.cpp
    manifest_test.cpp
    scenarios_test.cpp
    design_points_test.cpp
    design_set_test.cpp
    sensitivity_study_test.cpp
    trajectory_encoder_test.cpp
  LIBS pipewalker::sweep)
