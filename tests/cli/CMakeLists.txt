# cli: the `pipewalker` executable end to end (exit codes, messages, files), one test file per
# command or concern. Helpers: tests/support/.
if(NOT TARGET pipewalker)
  return()
endif()
# pipewalker_add_cli_test(NAME libs...): NAME_test.cpp as the executable NAME_tests.
function(pipewalker_add_cli_test name)
  pipewalker_add_test(${name}_tests SOURCES ${name}_test.cpp LIBS ${ARGN})
  add_dependencies(${name}_tests pipewalker)
endfunction()
pipewalker_add_cli_test(speed_cli pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(honest_cli pipewalker::core)
pipewalker_add_cli_test(optimize_cli pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(safety_cli pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(resume_cli pipewalker::core)
pipewalker_add_cli_test(sweep_cli pipewalker::core pipewalker::io pipewalker::hdf5)
pipewalker_add_cli_test(study_cli pipewalker::core pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(trajectory_cli pipewalker::io pipewalker::hdf5)
pipewalker_add_cli_test(faults_cli pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(uncertainty_cli pipewalker::sweep pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(scenarios_cli pipewalker::io pipewalker::hdf5 nlohmann_json::nlohmann_json)

# Run in a directory holding a file named after each shared library pipewalker needs (not a
# library), it loads its own libraries all the same: none from the working directory.
add_test(NAME cli_libraries_not_from_the_working_directory
  COMMAND sh -c "d=$(mktemp -d) && cd \"$d\" && for l in $(ldd \"$1\" | awk '/=>/ {print $1}'); do echo 'not a library' > \"$l\"; done && \"$1\" --version; rc=$?; rm -rf \"$d\"; exit $rc"
          sh $<TARGET_FILE:pipewalker>)
set_tests_properties(cli_libraries_not_from_the_working_directory PROPERTIES PASS_REGULAR_EXPRESSION "^pipewalker [0-9]")

# xarray/h5netcdf read a sweep file (with /trajectories) as labelled arrays.
if(EXISTS ${PIPEWALKER_PYTHON})
  set(_xr_file ${CMAKE_CURRENT_BINARY_DIR}/sweep_xarray/table2.h5)
  add_test(NAME sweep_xarray_setup
    COMMAND $<TARGET_FILE:pipewalker> sweep ${PROJECT_SOURCE_DIR}/configs/paper/table2.toml
            -o ${_xr_file} --force --quiet --set "output.trajectories=\"best\"" --set output.best=4)
  set_tests_properties(sweep_xarray_setup PROPERTIES FIXTURES_SETUP sweep_xarray_file)
  add_test(NAME sweep_xarray_test COMMAND ${PIPEWALKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_xarray_test.py ${_xr_file})
  set_tests_properties(sweep_xarray_test PROPERTIES FIXTURES_REQUIRED sweep_xarray_file)
endif()
pipewalker_add_cli_test(pareto_cli pipewalker::io nlohmann_json::nlohmann_json)
pipewalker_add_cli_test(optimize_goal_cli nlohmann_json::nlohmann_json)
