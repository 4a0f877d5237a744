# job: [define] (derived quantities) read, checked and evaluated, and the question tables' keys.
pipewalker_add_test(job_tests
  SOURCES
    define_test.cpp
  LIBS pipewalker::io pipewalker::sweep)
