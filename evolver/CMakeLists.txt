# evolver: MAP-Elites over SRBD policies, the batch evaluators and the evolver process.
add_library(evolver STATIC
  map_elites.cpp map_elites_options.cpp scalar_evaluator.cpp batched_evaluator.cpp worker_pool.cpp make_evaluator.cpp
  evolver_run.cpp progress_publisher.cpp output_files.cpp)
target_include_directories(evolver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evolver PUBLIC core)
# The batched kernel: fused multiply-adds (ISO C++ mode turns contraction off by default). The
# result does not depend on the lane, so contraction keeps results independent of threads.
set_source_files_properties(batched_evaluator.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")

add_executable(evoloco-evolver evolver_main.cpp)
target_link_libraries(evoloco-evolver PRIVATE evolver)
install(TARGETS evoloco-evolver RUNTIME DESTINATION bin)

# evoloco-bench: steps per second of the scalar and batched evaluators (docs/evolver-profile.md).
add_executable(evoloco-bench bench_main.cpp)
target_link_libraries(evoloco-bench PRIVATE evolver)
install(TARGETS evoloco-bench RUNTIME DESTINATION bin)
