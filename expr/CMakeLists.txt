# pipewalker::expr — arithmetic expressions over named numbers (muParser): [define]'s derived
# keys and the objectives and constraints of [optimize] and [pareto] (expr/expression.hpp).
find_package(muparser REQUIRED)
file(GLOB expr_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_expr ${expr_sources})
add_library(pipewalker::expr ALIAS pipewalker_expr)
target_include_directories(pipewalker_expr PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/pipewalker>)
target_link_libraries(pipewalker_expr PUBLIC pipewalker::job pipewalker::core PRIVATE muparser::muparser pipewalker::warnings)

# Installed: the library and its headers (include/pipewalker/expr/), in the package config.
pipewalker_install_library(pipewalker_expr expr)
