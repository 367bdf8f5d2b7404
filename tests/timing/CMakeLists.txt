# Timing: the per-tick histogram, sample statistics, real-time settings and the CPU load
# generator (unit), and the real-time stack at 1 kHz (label timing; RUN_SERIAL so no other
# test competes for the 2 CPUs while it measures).
evoloco_add_test(tick_histogram_test SOURCES tick_histogram_test.cpp LIBS core LABEL unit)
evoloco_add_test(realtime_test SOURCES realtime_test.cpp LIBS core LABEL unit)
evoloco_add_test(sample_stats_test SOURCES sample_stats_test.cpp LIBS timing LABEL unit)
evoloco_add_test(cpu_load_test SOURCES cpu_load_test.cpp LIBS timing LABEL unit)
evoloco_add_test(stack_probe_test SOURCES stack_probe_test.cpp LIBS timing LABEL unit)

evoloco_add_test(timing_bench_test SOURCES timing_bench_test.cpp
                 LIBS timing nlohmann_json::nlohmann_json LABEL timing NETNS
                 TIMEOUT 180)
add_dependencies(timing_bench_test evoloco-simulator evoloco-controller evoloco-timing-bench)
set_tests_properties(timing_bench_test PROPERTIES RUN_SERIAL TRUE)
