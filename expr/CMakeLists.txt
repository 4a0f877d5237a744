# pipewalker::expr — arithmetic expressions over named numbers (muParser): [define]'s derived
# keys and the objectives and constraints of [optimize] and [pareto] (expr/expression.hpp).
find_package(muparser REQUIRED)
file(GLOB expr_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipewalker_expr ${expr_sources})
add_library(pipewalker::expr ALIAS pipewalker_expr)
target_include_directories(pipewalker_expr PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pipewalker_expr PUBLIC pipewalker::job pipewalker::core PRIVATE muparser::muparser pipewalker::warnings)
