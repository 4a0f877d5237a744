# pipewalker::io — job files (toml++) and HDF5 output. Every io/*.cpp belongs to it.
file(GLOB io_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_io ${io_sources})
add_library(pipewalker::io ALIAS pipewalker_io)
target_link_libraries(pipewalker_io
  PUBLIC pipewalker::job pipewalker::expr pipewalker::core tomlplusplus::tomlplusplus pipewalker::hdf5
  PRIVATE pipewalker::warnings)
# Trajectory chunks are compressed in worker threads (io/hdf5_chunk_codec.cpp): zlib (HDF5's
# own bytes), libdeflate (the same deflate format, faster) and LZ4 (the H5Z-LZ4 filter's format).
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(pipewalker_codecs REQUIRED IMPORTED_TARGET libdeflate liblz4)
target_link_libraries(pipewalker_io PRIVATE ZLIB::ZLIB PkgConfig::pipewalker_codecs)

# Installed: the library and its headers (include/pipewalker/io/), in the package config.
pipewalker_install_library(pipewalker_io io)
