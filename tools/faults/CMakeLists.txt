# faults: network faults and process death. The LCM relay that impairs the robot link (loss,
# delay, duplication, reordering, blackouts) for tests and benchmarks, the kill matrix, and the
# fault benchmark (the stack under those impairments, and kill -9 of each process).
add_library(faults STATIC lcm_relay.cpp)
target_include_directories(faults PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(faults PUBLIC core)

add_executable(evoloco-lcm-relay relay_main.cpp)
target_link_libraries(evoloco-lcm-relay PRIVATE faults)

find_package(nlohmann_json 3 REQUIRED)  # nlohmann-json3-dev (scripts/setup)
add_library(kill_matrix STATIC kill_matrix.cpp)
target_include_directories(kill_matrix PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(kill_matrix PUBLIC timing logger)

add_library(fault_bench STATIC fault_bench.cpp)
target_link_libraries(fault_bench PUBLIC kill_matrix timing nlohmann_json::nlohmann_json)
add_executable(evoloco-fault-bench fault_bench_main.cpp)
target_link_libraries(evoloco-fault-bench PRIVATE fault_bench)
target_compile_definitions(evoloco-fault-bench PRIVATE EVOLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The programs the benchmark starts.
add_dependencies(evoloco-fault-bench evoloco-lcm-relay evoloco-simulator evoloco-controller
                 evoloco-launch evoloco-logger)
