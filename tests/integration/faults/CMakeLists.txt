# faults integration tests: the LCM relay over real multicast, the real stack through it (5 %
# loss while walking, a 50 ms blackout, lockstep under loss) and the kill matrix under the real
# launcher, each inside a private network namespace.
evoloco_add_test(lcm_relay_test SOURCES lcm_relay_test.cpp LIBS faults LABEL integration NETNS
                 TIMEOUT 120)
evoloco_add_test(network_faults_test SOURCES network_faults_test.cpp LIBS timing
                 LABEL integration NETNS TIMEOUT 300)
add_dependencies(network_faults_test evoloco-simulator evoloco-controller evoloco-lcm-relay
                 evoloco-evolver)
# Real-time walks: alone on the CPUs, like the timing test.
set_tests_properties(network_faults_test PROPERTIES RUN_SERIAL TRUE)
evoloco_add_test(kill_matrix_test SOURCES kill_matrix_test.cpp LIBS kill_matrix
                 LABEL integration NETNS TIMEOUT 300)
add_dependencies(kill_matrix_test evoloco-simulator evoloco-controller evoloco-logger
                 evoloco-launch evoloco-evolver)
set_tests_properties(kill_matrix_test PROPERTIES RUN_SERIAL TRUE)
