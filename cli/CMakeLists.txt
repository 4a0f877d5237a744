# The `pipewalker` executable: main.cpp plus one cmd_<name>.cpp per subcommand (self-registering),
# on the application layer (app/) it shares with the Python module.
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(pipewalker main.cpp interrupted.cpp ${command_sources})
target_link_libraries(pipewalker PRIVATE pipewalker::app CLI11::CLI11 nlohmann_json::nlohmann_json pipewalker::warnings)
# A unity build, six sources a unit: every command includes CLI11 (header-only), about 10 s of
# a Release compile each on its own, 20 s for all of them this way. Each cmd_<name>.cpp keeps its
# helpers in pw::cli::cmd_<name>, so that the sources can share a unit.
set_target_properties(pipewalker PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin
  UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 6)
# `pareto` loads the pagmo2 module from bin/../LIBDIR/pipewalker (optim/pareto_loader.cpp).
add_dependencies(pipewalker pipewalker_pagmo)

# Installed: bin/pipewalker, and the man page and bash completion made from its --help
# (cmake/pipewalker_help_pages.cmake) whenever the executable or the script changes.
install(TARGETS pipewalker RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
set(pw_man ${PROJECT_BINARY_DIR}/share/man/man1/pipewalker.1)
set(pw_completion ${PROJECT_BINARY_DIR}/share/bash-completion/completions/pipewalker)
add_custom_command(OUTPUT ${pw_man} ${pw_completion}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share/man/man1
          ${PROJECT_BINARY_DIR}/share/bash-completion/completions
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:pipewalker> -DMAN=${pw_man} -DCOMPLETION=${pw_completion}
          -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/pipewalker_help_pages.cmake
  DEPENDS pipewalker ${PROJECT_SOURCE_DIR}/cmake/pipewalker_help_pages.cmake
  COMMENT "pipewalker.1 and the bash completion from pipewalker --help" VERBATIM)
# Installed compressed, as Debian policy wants man pages (gzip -9n: no name or time stamp inside,
# the same bytes from every build).
find_program(PIPEWALKER_GZIP gzip REQUIRED)
add_custom_command(OUTPUT ${pw_man}.gz
  COMMAND ${PIPEWALKER_GZIP} -9nkf ${pw_man}
  DEPENDS ${pw_man}
  COMMENT "pipewalker.1.gz" VERBATIM)
add_custom_target(pipewalker_help_pages ALL DEPENDS ${pw_man} ${pw_man}.gz ${pw_completion})
install(FILES ${pw_man}.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime)
install(FILES ${pw_completion} DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions COMPONENT runtime)
