# The Python module `pipewalker` (python/): pytest over tests/python_module/ with the module of
# this build (PYTHONPATH=build/python) against this build's executable, and a fresh clone in
# which the module builds and imports. Debian's /usr/bin/python3 (python3-pytest, -xarray,
# -h5netcdf, -scipy).

if(NOT EXISTS ${PIPEWALKER_PYTHON} OR NOT TARGET pipewalker_python)
  message(WARNING "no /usr/bin/python3 or no Python module target: the module's tests are not registered")
  return()
endif()

set(pw_module_env
  PYTHONPATH=${PROJECT_BINARY_DIR}/python
  PIPEWALKER_EXE=${PROJECT_BINARY_DIR}/bin/pipewalker
  PIPEWALKER_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  PIPEWALKER_MIN_TESTS=33
  PYTHONDONTWRITEBYTECODE=1
  MPLBACKEND=Agg)

# pytest's exit code 5 (nothing collected) fails like any other; conftest.py also fails when
# fewer tests than expected are collected.
add_test(NAME python_module
  COMMAND ${PIPEWALKER_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(python_module PROPERTIES ENVIRONMENT "${pw_module_env}" TIMEOUT 600 LABELS python)

# A fresh clone configures with the module; this build's module imports with a clean
# environment (CI's tree is a fresh clone after the README's setup). The script's --full also
# builds the clone's module (minutes: by hand).
add_test(NAME python_module_fresh_clone
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fresh_clone.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(python_module_fresh_clone PROPERTIES TIMEOUT 300 LABELS python)
