# What `cmake --install build --prefix P` installs, part 1 (included before the layers):
# the install directories and pipewalker_install_library(), which each layer's CMakeLists.txt
# calls for its library. Part 2, cmake/pipewalker_package.cmake, writes the package config,
# installs the documents and sets up CPack.
include(GNUInstallDirs)

# pipewalker_install_library(TARGET LAYER): lib/libTARGET.a, the layer's headers in
# include/pipewalker/LAYER/ (they include each other as "LAYER/name.hpp"), exported as
# pipewalker::LAYER (find_package(pipewalker CONFIG)).
function(pipewalker_install_library target layer)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${layer})
  install(TARGETS ${target} EXPORT pipewalker-targets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
  file(GLOB headers ${PROJECT_SOURCE_DIR}/${layer}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pipewalker/${layer} COMPONENT development)
endfunction()
