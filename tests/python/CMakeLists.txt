# Python side (pipewalker.results, pipewalker.plot, scripts/notebooks): tests on real pipewalker
# output, with the build tree's package (PYTHONPATH=build/python). Debian's /usr/bin/python3 only
# (h5py, xarray, h5netcdf, netCDF4, matplotlib, pillow, nbclient, ipykernel); the fixture test
# runs the executable, the others need its files.
if(NOT EXISTS ${PIPEWALKER_PYTHON} OR NOT TARGET pipewalker)
  message(WARNING "${PIPEWALKER_PYTHON} or the executable missing: the Python tests are not registered")
  return()
endif()

set(pw_py_dir ${CMAKE_CURRENT_SOURCE_DIR})
set(pw_py_env
  PIPEWALKER_EXE=${PROJECT_BINARY_DIR}/bin/pipewalker
  PIPEWALKER_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  PIPEWALKER_PY_RESULTS=${PROJECT_BINARY_DIR}/python-results
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  PYTHONDONTWRITEBYTECODE=1
  MPLBACKEND=Agg)

add_test(NAME python_fixtures COMMAND ${PIPEWALKER_PYTHON} ${pw_py_dir}/make_fixtures.py)
set_tests_properties(python_fixtures PROPERTIES
  FIXTURES_SETUP pipewalker_python_results ENVIRONMENT "${pw_py_env}" TIMEOUT 120)

foreach(name data plots animation cli notebook trajectories sensitivity uncertainty)
  add_test(NAME python_${name} COMMAND ${PIPEWALKER_PYTHON} ${pw_py_dir}/test_${name}.py)
  set_tests_properties(python_${name} PROPERTIES
    FIXTURES_REQUIRED pipewalker_python_results ENVIRONMENT "${pw_py_env}" TIMEOUT 180 LABELS python)
endforeach()

# Every kind of file read by h5py, xarray (h5netcdf, netcdf4), netCDF4-python and ncdump: the
# same labels and attributes from each, no crash (each reader in its own process).
add_test(NAME python_readers COMMAND ${PIPEWALKER_PYTHON} ${pw_py_dir}/test_readers.py)
set_tests_properties(python_readers PROPERTIES ENVIRONMENT "${pw_py_env}" TIMEOUT 300 LABELS python)

# Verified data end to end (h5py), and a full disk: a 1 MiB tmpfs (root; skipped with a message
# where mounting is impossible, never under CI=true).
foreach(name verified write_errors)
  add_test(NAME python_${name} COMMAND ${PIPEWALKER_PYTHON} ${pw_py_dir}/test_${name}.py)
  set_tests_properties(python_${name} PROPERTIES
    ENVIRONMENT "PIPEWALKER_EXE=${PROJECT_BINARY_DIR}/bin/pipewalker;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 180)
endforeach()
