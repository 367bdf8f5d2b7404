# robot_check: drives any robot process (simulator or hardware driver) over LCM and checks it
# against the hardware contract in docs/lcm-interface.md.
add_library(robot_check STATIC robot_checker.cpp)
target_include_directories(robot_check PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(robot_check PUBLIC core lcmtypes)

add_executable(evoloco-robot-check main.cpp)
target_link_libraries(evoloco-robot-check PRIVATE robot_check)
