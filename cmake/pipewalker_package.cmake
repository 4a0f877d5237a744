# What `cmake --install build --prefix P` installs, part 2 (included after the layers; part 1 is
# cmake/pipewalker_install.cmake):
#   lib/cmake/pipewalker/        the package config: find_package(pipewalker CONFIG) gives
#                                pipewalker::core, ::job, ::io, ::sweep, ::optim, ::app
#   share/doc/pipewalker/        README.md, LICENSE, CITATION.cff, docs/MODEL.md, docs/PAPER.md, io/HDF5_LAYOUT.md,
#                                examples/paper/ (the paper's jobs, its tables, paper_tables.py)
# and `cpack -G DEB` (in the build directory) makes a Debian package of the same files under /usr
# that declares what it needs (shared libraries found by dpkg-shlibdeps, the Python packages).
include(CMakePackageConfigHelpers)

# The libraries' own interface targets travel with them.
set_target_properties(pipewalker_warnings PROPERTIES EXPORT_NAME warnings)
set_target_properties(pipewalker_hdf5 PROPERTIES EXPORT_NAME hdf5)
install(TARGETS pipewalker_warnings pipewalker_hdf5 EXPORT pipewalker-targets)

set(pw_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/pipewalker)
install(EXPORT pipewalker-targets NAMESPACE pipewalker:: FILE pipewalkerTargets.cmake DESTINATION ${pw_cmake_dir}
        COMPONENT development)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/pipewalkerConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/pipewalkerConfig.cmake INSTALL_DESTINATION ${pw_cmake_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pipewalkerConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pipewalkerConfig.cmake ${PROJECT_BINARY_DIR}/pipewalkerConfigVersion.cmake
        DESTINATION ${pw_cmake_dir} COMPONENT development)

# Documents and the paper's examples (runnable from the installed tool alone).
set(pw_doc_dir ${CMAKE_INSTALL_DATADIR}/doc/pipewalker)
install(FILES README.md LICENSE CITATION.cff docs/MODEL.md docs/PAPER.md io/HDF5_LAYOUT.md DESTINATION ${pw_doc_dir}
        COMPONENT runtime)
file(GLOB pw_paper_jobs ${PROJECT_SOURCE_DIR}/configs/paper/*.toml)
install(FILES ${pw_paper_jobs} DESTINATION ${pw_doc_dir}/examples/paper COMPONENT runtime)
install(FILES tests/data/table1.csv tests/data/table2.csv tests/data/table3.csv
        DESTINATION ${pw_doc_dir}/examples/paper/reference COMPONENT runtime)
install(PROGRAMS scripts/paper_tables.py DESTINATION ${pw_doc_dir}/examples/paper COMPONENT runtime)

# ---- the Debian package ------------------------------------------------------------------------
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME pipewalker)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "pipewalker developers <pipewalker@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "maximum speed and design optimisation of an eight-legged robot walking in a pipe")
set(CPACK_PACKAGE_DESCRIPTION "Design-space exploration of the in-pipe walking robot of Bolotnik, Kostin and Chernousko \
(1996): the executable pipewalker (sweeps, sensitivity, NLopt refinement into netCDF-4/HDF5 files), the Python \
package pipewalker (pipewalker.results, pipewalker.plot), the C++ libraries with their CMake package config.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # libtbb12, libnlopt-cxx0, libhdf5-103-1, ... from the binaries
execute_process(COMMAND ${PIPEWALKER_PYTHON_EXECUTABLE} -c "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"
                OUTPUT_VARIABLE pw_py_version OUTPUT_STRIP_TRAILING_WHITESPACE)
if(pw_py_version MATCHES "^3\\.([0-9]+)$")
  math(EXPR pw_py_next "${CMAKE_MATCH_1} + 1")
  set(pw_py_range "python3 (>= ${pw_py_version}), python3 (<< 3.${pw_py_next}), ")
endif()
# The module is compiled for this Python version; the package's Python code needs these.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "${pw_py_range}python3-numpy, python3-xarray, python3-h5py, python3-h5netcdf")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-pil, python3-netcdf4, netcdf-bin")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libtbb-dev, libnlopt-cxx-dev, libhdf5-dev, libtomlplusplus-dev, \
nlohmann-json3-dev, libboost-dev, libdeflate-dev, liblz4-dev, zlib1g-dev, libpagmo-dev, libmuparser-dev, python3-scipy")
include(CPack)
