# The install: a temporary prefix, find_package(pipewalker) in a project of its own, and the
# Debian package (cpack -G DEB), each run outside the source tree (install_test.sh).
if(NOT TARGET pipewalker OR NOT TARGET pipewalker_python)
  message(WARNING "the executable or the Python module is not built: the install test is not registered")
  return()
endif()
add_test(NAME install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
# RUN_SERIAL: cpack reads the whole build tree while it packages it.
set_tests_properties(install PROPERTIES TIMEOUT 600 LABELS install RUN_SERIAL TRUE)
