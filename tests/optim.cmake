# optim: the NLopt adapter on synthetic problems, and the refinement of V_exact on the model.
if(TARGET pipewalker::optim)
  pipewalker_add_test(optim_adapter_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/optim_adapter_test.cpp
    LIBS pipewalker::optim)
  pipewalker_add_test(optim_model_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/optim_model_test.cpp
    LIBS pipewalker::optim pipewalker::core)
endif()
if(TARGET pipewalker AND TARGET pipewalker::io)
  pipewalker_add_test(optim_cli_tests
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/optim_cli_test.cpp
    LIBS pipewalker::io nlohmann_json::nlohmann_json)
  add_dependencies(optim_cli_tests pipewalker)
endif()
