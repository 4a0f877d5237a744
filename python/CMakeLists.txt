# The Python module `pipewalker` (pybind11): build/python/pipewalker/ holds __init__.py and the
# compiled _core, importable by /usr/bin/python3 with PYTHONPATH=build/python. It links the same
# libraries as the executable; Python only shapes the results (xarray).
set(PIPEWALKER_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${PIPEWALKER_PYTHON_EXECUTABLE})
find_package(pybind11 CONFIG REQUIRED)

set(pw_python_dir ${PROJECT_BINARY_DIR}/python/pipewalker)
pybind11_add_module(pipewalker_python MODULE core_module.cpp)
set_target_properties(pipewalker_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${pw_python_dir})
target_link_libraries(pipewalker_python PRIVATE pipewalker::app pipewalker::sweep pipewalker::optim
                      pipewalker::io pipewalker::core pipewalker::warnings)

# The pure-Python part (the API, pipewalker.results, pipewalker.plot), copied next to _core: the
# build tree's package is the installed one (a change re-runs the copy).
file(GLOB_RECURSE pw_python_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/pipewalker
     ${CMAKE_CURRENT_SOURCE_DIR}/pipewalker/*.py)
foreach(name ${pw_python_sources})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/pipewalker/${name} ${pw_python_dir}/${name} COPYONLY)
endforeach()
