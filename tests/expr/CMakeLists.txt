# expr: the expression unit (muParser) and expressions over a design's outputs and keys.
pipewalker_add_test(expr_tests
  SOURCES
    expression_test.cpp
  LIBS pipewalker::expr)
