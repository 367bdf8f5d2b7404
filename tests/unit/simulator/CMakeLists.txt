evoloco_add_test(ode_world_test SOURCES ode_world_test.cpp LIBS simulator LABEL unit)
evoloco_add_test(simulator_test SOURCES simulator_test.cpp LIBS simulator LABEL unit)
evoloco_add_test(simulator_options_test SOURCES simulator_options_test.cpp LIBS simulator
                 LABEL unit)
evoloco_add_test(perturbation_test SOURCES perturbation_test.cpp LIBS simulator LABEL unit)
