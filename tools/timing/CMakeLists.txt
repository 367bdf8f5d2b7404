# timing: the soft-real-time benchmark of the stack (evoloco-timing-bench) and its parts:
# sample statistics, a CPU load generator, a bus probe (child processes: core/process).
add_library(timing STATIC cpu_load.cpp sample_stats.cpp stack_probe.cpp
                          timing_bench.cpp timing_bench_options.cpp)
target_include_directories(timing PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(timing PUBLIC core PRIVATE nlohmann_json::nlohmann_json)

add_executable(evoloco-timing-bench timing_bench_main.cpp)
target_link_libraries(evoloco-timing-bench PRIVATE timing)
target_compile_definitions(evoloco-timing-bench PRIVATE EVOLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The programs the benchmark starts.
add_dependencies(evoloco-timing-bench evoloco-simulator evoloco-controller)
