evoloco_add_test(controller_process_test SOURCES controller_process_test.cpp LIBS core
                 LABEL integration NETNS TIMEOUT 400)
add_dependencies(controller_process_test evoloco-simulator evoloco-controller evoloco-evolver)
