# Tests: GoogleTest under ctest. Each area registers its own in tests/<area>.cmake.
find_package(GTest REQUIRED)
include(GoogleTest)

# pipewalker_add_test(NAME sources... LIBS libs...)
function(pipewalker_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main pipewalker::warnings)
  target_compile_definitions(${name} PRIVATE
    PIPEWALKER_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PIPEWALKER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PIPEWALKER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# PIPEWALKER_TEST_AREAS: e.g. "core;io" to configure only those areas (development); empty: all.
set(PIPEWALKER_TEST_AREAS "" CACHE STRING "Test areas to build (tests/<area>.cmake); empty for all")
file(GLOB area_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f ${area_files})
  get_filename_component(area ${f} NAME_WE)
  if(PIPEWALKER_TEST_AREAS STREQUAL "" OR area IN_LIST PIPEWALKER_TEST_AREAS)
    include(${f})
  endif()
endforeach()
