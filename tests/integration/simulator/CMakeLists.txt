evoloco_add_test(simulator_process_test SOURCES simulator_process_test.cpp LIBS core
                 LABEL integration NETNS TIMEOUT 120)
add_dependencies(simulator_process_test evoloco-simulator)
