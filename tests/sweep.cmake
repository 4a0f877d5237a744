# sweep: the grid and chunks (unit), and `pipewalker sweep/merge/report` end to end.
if(TARGET pipewalker::sweep)
  pipewalker_add_test(sweep_grid_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/sweep_grid_test.cpp ${CMAKE_CURRENT_LIST_DIR}/sweep_evaluate_test.cpp
    LIBS pipewalker::sweep)
  # Sampling (Sobol/LHS/random) and the sensitivity estimators: known answers, no robot.
  pipewalker_add_test(sampling_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/sampling_test.cpp ${CMAKE_CURRENT_LIST_DIR}/sensitivity_test.cpp
    LIBS pipewalker::sweep)
endif()

if(TARGET pipewalker AND TARGET pipewalker::sweep)
  pipewalker_add_test(sweep_cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/sweep_cli_test.cpp
    LIBS pipewalker::core pipewalker::hdf5)
  add_dependencies(sweep_cli_tests pipewalker)

  # xarray/h5netcdf read a sweep file (with /trajectories) as labelled arrays (Debian's python3).
  if(NOT EXISTS /usr/bin/python3)
    message(WARNING "/usr/bin/python3 not found: sweep_xarray_test not registered")
    return()
  endif()
  set(_xr_file ${CMAKE_CURRENT_BINARY_DIR}/sweep_xarray/table2.h5)
  add_test(NAME sweep_xarray_setup
    COMMAND $<TARGET_FILE:pipewalker> sweep ${PROJECT_SOURCE_DIR}/configs/paper/table2.toml
            -o ${_xr_file} --force --quiet --set "output.trajectories=\"best\"" --set output.best=4)
  set_tests_properties(sweep_xarray_setup PROPERTIES FIXTURES_SETUP sweep_xarray_file)
  add_test(NAME sweep_xarray_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/sweep_xarray_test.py ${_xr_file})
  set_tests_properties(sweep_xarray_test PROPERTIES FIXTURES_REQUIRED sweep_xarray_file)
endif()

# Sampled / listed sweeps and `pipewalker sensitivity` end to end.
if(TARGET pipewalker AND TARGET pipewalker::sweep)
  pipewalker_add_test(study_cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/study_cli_test.cpp
    LIBS pipewalker::core pipewalker::io nlohmann_json::nlohmann_json)
  add_dependencies(study_cli_tests pipewalker)
endif()
