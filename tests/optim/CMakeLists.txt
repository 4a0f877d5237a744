# optim: the NLopt adapter on synthetic problems, and the refinement of V_exact on the model.
pipewalker_add_test(optim_tests
  SOURCES
    nlopt_adapter_test.cpp
    speed_objective_test.cpp
  LIBS pipewalker::optim pipewalker::core)
