# Tests: GoogleTest under ctest, one folder per layer, each test file named by the unit it tests
# (tests/core/gait_test.cpp tests core/gait.cpp). Shared helpers in tests/support/, reference
# data in tests/data/.
find_package(GTest REQUIRED)
include(GoogleTest)

# pipewalker_add_test(NAME SOURCES sources... LIBS libs...)
function(pipewalker_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main pipewalker::warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # Unity build, eight files a unit: GoogleTest and project headers parsed once a unit, not a file.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  # The code under test is the libraries' (Release); a test's own code compiles at -O1, a fifth
  # faster to build than -O3 (the same IEEE results: no -ffast-math, no FMA contraction in ISO C++).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  target_compile_definitions(${name} PRIVATE
    PIPEWALKER_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    PIPEWALKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PIPEWALKER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# Debian's interpreter, which has the packages the Python tests use (not the python3 first on PATH).
set(PIPEWALKER_PYTHON /usr/bin/python3)

# PIPEWALKER_TEST_AREAS: e.g. "core;io" to configure only those folders (development); empty: all.
set(PIPEWALKER_TEST_AREAS "" CACHE STRING "Test folders to build (tests/<folder>/); empty for all")
foreach(area core job expr io sweep optim cli docs python python_module slurm install)
  if(PIPEWALKER_TEST_AREAS STREQUAL "" OR area IN_LIST PIPEWALKER_TEST_AREAS)
    add_subdirectory(${area})
  endif()
endforeach()
