# pipewalker::io — job files (toml++) and HDF5 output. Every io/*.cpp belongs to it.
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_io ${io_sources})
add_library(pipewalker::io ALIAS pipewalker_io)
target_link_libraries(pipewalker_io
  PUBLIC pipewalker::core tomlplusplus::tomlplusplus pipewalker::hdf5
  PRIVATE pipewalker::warnings)
# zlib: trajectory chunks are deflated in worker threads (io/hdf5_chunk_codec.cpp).
find_package(ZLIB REQUIRED)
target_link_libraries(pipewalker_io PRIVATE ZLIB::ZLIB)
