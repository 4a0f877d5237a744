# docs: docs/MODEL.md's symbols table against the parameter table and the job reader (C++), and
# the link check: every relative link in the Markdown files and the notebook resolves to a
# tracked file (and heading), every docs/*.md mention in code resolves, and no tracked file
# points outside the clone. The self-test checks the checker on a repository with known problems.
pipewalker_add_test(docs_keys_tests SOURCES docs_keys_test.cpp LIBS pipewalker::core pipewalker::io)
if(EXISTS ${PIPEWALKER_PYTHON})
  add_test(NAME docs_links COMMAND ${PIPEWALKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_links_selftest COMMAND ${PIPEWALKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/docs_links_test.py --self-test)
  set_tests_properties(docs_links docs_links_selftest PROPERTIES LABELS docs TIMEOUT 60)
endif()

# The layers (docs/ARCHITECTURE.md): each folder includes only the folders below it.
if(EXISTS ${PIPEWALKER_PYTHON})
  add_test(NAME docs_layers COMMAND ${PIPEWALKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py ${PROJECT_SOURCE_DIR})
  add_test(NAME docs_layers_selftest COMMAND ${PIPEWALKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/layers_test.py --self-test)
  set_tests_properties(docs_layers docs_layers_selftest PROPERTIES LABELS docs TIMEOUT 60)
endif()
