# The HDF5 layer (io/hdf5, io/sweep_fields, io/sweep_file): the field table against
# io/HDF5_LAYOUT.md, domain checks, write errors; verified data end to end (Python, h5py).
pipewalker_add_test(layer_tests
  SOURCES
    ${CMAKE_CURRENT_LIST_DIR}/sweep_layout_test.cpp
  LIBS pipewalker::io)

if(TARGET pipewalker AND EXISTS /usr/bin/python3)
  add_test(NAME python_verified COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/python/test_verified.py)
  set_tests_properties(python_verified PROPERTIES
    ENVIRONMENT "PIPEWALKER_EXE=${PROJECT_BINARY_DIR}/bin/pipewalker;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 180)
endif()

# Full disk: a 1 MiB tmpfs (root; skipped with a message where mounting is impossible, never
# under CI=true).
if(TARGET pipewalker AND EXISTS /usr/bin/python3)
  add_test(NAME python_write_errors COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/python/test_write_errors.py)
  set_tests_properties(python_write_errors PROPERTIES
    ENVIRONMENT "PIPEWALKER_EXE=${PROJECT_BINARY_DIR}/bin/pipewalker;PYTHONDONTWRITEBYTECODE=1" TIMEOUT 180)
endif()
