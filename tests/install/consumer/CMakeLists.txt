# A project of a user's own, built against an installed pipewalker: find_package(pipewalker CONFIG)
# and the libraries as pipewalker::core, ::io (tests/install/install_test.sh builds and runs it).
cmake_minimum_required(VERSION 3.20)
project(pipewalker_consumer LANGUAGES C CXX)
# The version asked for: the install test passes the installed executable's major.minor (its
# package config accepts the same minor version only: SameMinorVersion).
set(PIPEWALKER_VERSION_WANTED "" CACHE STRING "pipewalker version for find_package (empty: any)")
find_package(pipewalker ${PIPEWALKER_VERSION_WANTED} CONFIG REQUIRED)
foreach(t core job io sweep optim app)
  if(NOT TARGET pipewalker::${t})
    message(FATAL_ERROR "find_package(pipewalker) gave no pipewalker::${t}")
  endif()
endforeach()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pipewalker::io pipewalker::core)
