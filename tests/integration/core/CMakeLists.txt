add_executable(lcm_echo_peer lcm_echo_peer.cpp)
target_link_libraries(lcm_echo_peer PRIVATE core)
evoloco_add_test(lcm_two_process_test SOURCES lcm_two_process_test.cpp LIBS core
                 LABEL integration NETNS TIMEOUT 60)
add_dependencies(lcm_two_process_test lcm_echo_peer)
