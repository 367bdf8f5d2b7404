# tools integration tests: the conformance checker against the real simulator and against a
# deliberately broken robot process, over udpm inside a private network namespace.
add_executable(fake_robot fake_robot.cpp)
target_link_libraries(fake_robot PRIVATE core)
set_target_properties(fake_robot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

evoloco_add_test(robot_check_test SOURCES robot_check_test.cpp LIBS core
                 LABEL integration NETNS TIMEOUT 180)
target_compile_definitions(robot_check_test PRIVATE FAKE_ROBOT="$<TARGET_FILE:fake_robot>")
add_dependencies(robot_check_test fake_robot evoloco-robot-check evoloco-simulator evoloco-keygen)

evoloco_add_test(launch_test SOURCES launch_test.cpp LIBS core LABEL integration NETNS TIMEOUT 180)
add_dependencies(launch_test evoloco-launch evoloco-simulator evoloco-controller)

evoloco_add_test(hostile_traffic_test SOURCES hostile_traffic_test.cpp LIBS core
                 LABEL integration NETNS TIMEOUT 240)
add_dependencies(hostile_traffic_test evoloco-spray evoloco-simulator evoloco-controller
                 evoloco-logger evoloco-log)
