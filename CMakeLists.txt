cmake_minimum_required(VERSION 3.20)
project(pipewalker VERSION 0.4.2 LANGUAGES C CXX)  # C: FindHDF5's C component needs it

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python module (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# No run path in the build tree either: every shared library the programs need is in the system's
# directories (the project's own are static; the pagmo2 module is loaded by its path). FindHDF5's
# libraries in hdf5/serial/ gave the build-tree programs a run path with an empty entry, so
# build/bin/pipewalker looked for its libraries in the current directory first (tested:
# tests/cli/CMakeLists.txt, cli_libraries_not_from_the_working_directory).
set(CMAKE_SKIP_BUILD_RPATH ON)

option(PIPEWALKER_BUILD_TESTS "Build the tests" ON)
option(PIPEWALKER_BUILD_BENCH "Build the benchmarks" ON)
option(PIPEWALKER_BUILD_PYTHON "Build the Python module (pybind11) into build/python" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C HL)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Boost 1.74 REQUIRED)  # header-only: Boost.Random (Sobol), Boost.Math (normal quantile)

# PIPEWALKER_SANITIZE=ON: every target built with AddressSanitizer and UndefinedBehaviorSanitizer,
# any UB report fatal (scripts/test.sh builds the unit tests so in build-sanitize/). -O1 keeps
# the tests fast; -g1 (line tables: reports name file and line) builds in 30% less time than -g.
# The AVX2 clones of the core's sample loops (core/simd.hpp) stay: their ifunc resolvers work
# under ASan.
option(PIPEWALKER_SANITIZE "Build every target with -fsanitize=address,undefined" OFF)
if(PIPEWALKER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -O1 -g1)
  add_link_options(-fsanitize=address,undefined)
endif()

# Warnings for the project's own targets only.
add_library(pipewalker_warnings INTERFACE)
target_compile_options(pipewalker_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                       -Wno-sign-conversion)
add_library(pipewalker::warnings ALIAS pipewalker_warnings)

# HDF5 as an imported target (FindHDF5 on Debian gives variables). Programs link HDF5's static
# archives where the system has them (Debian's libhdf5-dev does): the shared libhdf5 brings 32
# more shared libraries (libcurl, GnuTLS, Kerberos, LDAP, ...) that every start maps and
# relocates, 830 page faults and 17 ms of CPU for `pipewalker --version` against 380 and 7 ms.
# The Python module and other shared objects link the shared library (the archives are not
# position-independent; h5py in the same interpreter uses that library too).
add_library(pipewalker_hdf5 INTERFACE)
target_include_directories(pipewalker_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
set(pw_hdf5_shared ${HDF5_HL_LIBRARIES} ${HDF5_LIBRARIES})
set(pw_hdf5_static "")
foreach(lib IN LISTS pw_hdf5_shared)
  if(NOT lib MATCHES "/libhdf5[^/]*\\.so$")  # HDF5's dependencies (libsz, libz, ...) stay as they are
    list(APPEND pw_hdf5_static "${lib}")
    continue()
  endif()
  string(REGEX REPLACE "\\.so$" ".a" archive "${lib}")
  if(NOT EXISTS "${archive}")  # a shared libhdf5 without its archive: the shared libraries for all
    set(pw_hdf5_static "${pw_hdf5_shared}")
    break()
  endif()
  list(APPEND pw_hdf5_static "${archive}")
endforeach()
set(pw_is_program "$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>")
target_link_libraries(pipewalker_hdf5 INTERFACE "$<${pw_is_program}:${pw_hdf5_static}>"
                      "$<$<NOT:${pw_is_program}>:${pw_hdf5_shared}>")
target_compile_definitions(pipewalker_hdf5 INTERFACE ${HDF5_DEFINITIONS})
add_library(pipewalker::hdf5 ALIAS pipewalker_hdf5)

set(PIPEWALKER_VERSION_STRING ${PROJECT_VERSION})

include(cmake/pipewalker_install.cmake)  # install directories, pipewalker_install_library()

add_subdirectory(core)
foreach(dir job expr io sweep optim app cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(PIPEWALKER_BUILD_PYTHON)
  add_subdirectory(python)
endif()

set(PIPEWALKER_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
include(cmake/pipewalker_package.cmake)  # package config, documents, CPack (cpack -G DEB)

if(PIPEWALKER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PIPEWALKER_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
