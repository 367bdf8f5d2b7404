# Logger integration tests: the logger and tool processes with a real publisher over udpm,
# inside a private network namespace.
add_executable(logger_test_publisher logger_test_publisher.cpp)
target_link_libraries(logger_test_publisher PRIVATE logger logger_test_samples)
set_target_properties(logger_test_publisher PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                      ${CMAKE_BINARY_DIR}/tests)

evoloco_add_test(logger_process_test SOURCES logger_process_test.cpp
                 LIBS logger logger_test_samples LABEL integration NETNS TIMEOUT 120)
target_compile_definitions(logger_process_test PRIVATE
  LOGGER_TEST_PUBLISHER="$<TARGET_FILE:logger_test_publisher>"
  LCM_LOGPLAYER="/usr/bin/lcm-logplayer")
add_dependencies(logger_process_test logger_test_publisher evoloco-logger evoloco-log)
# With the simulator in the build: a lockstep simulator run recorded and verified.
if(TARGET evoloco-simulator)
  target_compile_definitions(logger_process_test PRIVATE
    EVOLOCO_SIMULATOR="$<TARGET_FILE:evoloco-simulator>")
  add_dependencies(logger_process_test evoloco-simulator)
endif()
# With the controller too: a recorded lockstep run that the controller producer reproduces.
if(TARGET evoloco-simulator AND TARGET evoloco-controller)
  target_compile_definitions(logger_process_test PRIVATE
    EVOLOCO_CONTROLLER="$<TARGET_FILE:evoloco-controller>")
  add_dependencies(logger_process_test evoloco-controller)
endif()
