# Benchmarks (Google Benchmark): one executable per bench/*_bench.cpp, in bin/.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE benchmark::benchmark pipewalker::core pipewalker::io pipewalker::warnings)
  foreach(lib pipewalker::sweep pipewalker::optim pipewalker::app)
    if(TARGET ${lib})
      target_link_libraries(${name} PRIVATE ${lib})
    endif()
  endforeach()
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endforeach()
# speed_dump: every number max_speed gives for seeded random designs, in hex-float, to diff two
# builds (bit-for-bit checks of a change to the core).
add_executable(speed_dump speed_dump.cpp)
target_link_libraries(speed_dump PRIVATE pipewalker::core pipewalker::warnings)
set_target_properties(speed_dump PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# compress_alone: a sweep file's trajectories compressed alone on T threads (issue 22, item 18's
# reference; bench/trajectory_write.sh runs it on each output).
add_executable(compress_alone compress_alone.cpp)
target_link_libraries(compress_alone PRIVATE pipewalker::io TBB::tbb pipewalker::warnings)
set_target_properties(compress_alone PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
