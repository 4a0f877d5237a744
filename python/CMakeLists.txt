# The Python package `pipewalker` (pybind11): build/python/pipewalker/ holds the compiled _core and
# the package's Python files (pipewalker, pipewalker.results, pipewalker.plot), importable by
# /usr/bin/python3 with PYTHONPATH=build/python; `cmake --install` installs that same directory. It
# links the same libraries as the executable; Python only shapes the results (xarray).
set(PIPEWALKER_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
set(PYBIND11_FINDPYTHON ON)
set(Python_EXECUTABLE ${PIPEWALKER_PYTHON_EXECUTABLE})
find_package(pybind11 CONFIG REQUIRED)

set(pw_python_dir ${PROJECT_BINARY_DIR}/python/pipewalker)
# No link-time optimisation of the module (pybind11's default when this is unset): it is a thin
# binding over libraries built without it, and GCC's serial LTO link took about 10 s of the build
# (and warned "using serial compilation").
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(pipewalker_python MODULE core_module.cpp)
set_target_properties(pipewalker_python PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${pw_python_dir})
target_link_libraries(pipewalker_python PRIVATE pipewalker::app pipewalker::sweep pipewalker::optim
                      pipewalker::io pipewalker::core pipewalker::warnings)
# The pagmo2 module beside _core (optim/pareto_loader.cpp looks there first), installed with it:
# copied again whenever the module is rebuilt.
add_custom_command(OUTPUT ${pw_python_dir}/libpipewalker_pagmo.so
                   COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:pipewalker_pagmo> ${pw_python_dir}/libpipewalker_pagmo.so
                   DEPENDS pipewalker_pagmo VERBATIM)
add_custom_target(pipewalker_python_pagmo ALL DEPENDS ${pw_python_dir}/libpipewalker_pagmo.so)
add_dependencies(pipewalker_python pipewalker_python_pagmo)

# The pure-Python part (the API, pipewalker.results, pipewalker.plot), copied next to _core: the
# build tree's package is the installed one (a change re-runs the copy).
file(GLOB_RECURSE pw_python_sources CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/pipewalker
     ${CMAKE_CURRENT_SOURCE_DIR}/pipewalker/*.py)
foreach(name ${pw_python_sources})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/pipewalker/${name} ${pw_python_dir}/${name} COPYONLY)
endforeach()

# Installed into the install prefix's Python site directory, chosen when installing (the prefix is
# known then): lib/python3/dist-packages under /usr (Debian's, also the .deb's), else
# lib/python3.X/dist-packages (Debian's /usr/local one); PIPEWALKER_INSTALL_PYTHONDIR overrides.
set(PIPEWALKER_INSTALL_PYTHONDIR "" CACHE STRING "Python site directory under the install prefix (empty: automatic)")
execute_process(COMMAND ${PIPEWALKER_PYTHON_EXECUTABLE} -c
                "import sys; print(f'lib/python{sys.version_info[0]}.{sys.version_info[1]}/dist-packages')"
                OUTPUT_VARIABLE pw_python_versioned_dir OUTPUT_STRIP_TRAILING_WHITESPACE)
install(CODE "
  set(pw_python_site \"${PIPEWALKER_INSTALL_PYTHONDIR}\")
  if(NOT pw_python_site)
    if(CMAKE_INSTALL_PREFIX MATCHES \"(^|/)usr/?$\")  # /usr, and CPack's staging directory .../usr
      set(pw_python_site lib/python3/dist-packages)
    else()
      set(pw_python_site ${pw_python_versioned_dir})
    endif()
  endif()" COMPONENT runtime)
install(DIRECTORY ${pw_python_dir} DESTINATION "\${pw_python_site}" COMPONENT runtime
        PATTERN "__pycache__" EXCLUDE PATTERN "*.pyc" EXCLUDE)
