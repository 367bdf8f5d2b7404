# evolver: MAP-Elites over SRBD policies, the batch evaluators and the evolver process.
add_library(evolver STATIC
  map_elites.cpp map_elites_options.cpp scalar_evaluator.cpp batched_evaluator.cpp batch_stream.cpp worker_pool.cpp make_evaluator.cpp
  evolver_run.cpp background_thread.cpp progress_publisher.cpp output_files.cpp evolver_reporter.cpp
  run_config.cpp evaluator_bench.cpp kernel_probe.cpp)
target_include_directories(evolver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evolver PUBLIC core nlohmann_json::nlohmann_json)
# The batched kernel: fused multiply-adds (ISO C++ mode turns contraction off by default). The
# result does not depend on the lane, so contraction keeps results independent of threads.
set_source_files_properties(batched_evaluator.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")

add_executable(evoloco-evolver evolver_main.cpp)
target_link_libraries(evoloco-evolver PRIVATE evolver)
# MPI only in the evolver process (ranks over Open MPI, evolver/mpi_ranks.h); the library and
# the tests do not link it.
if(EVOLOCO_HAVE_MPI)
  add_library(evolver_mpi STATIC mpi_ranks.cpp)
  target_link_libraries(evolver_mpi PUBLIC evolver MPI::MPI_CXX)
  target_link_libraries(evoloco-evolver PRIVATE evolver_mpi)
  target_compile_definitions(evoloco-evolver PRIVATE EVOLOCO_HAVE_MPI=1)
endif()
install(TARGETS evoloco-evolver RUNTIME DESTINATION bin)

# evoloco-bench: steps per second of the scalar and batched evaluators (docs/evolver-profile.md).
add_executable(evoloco-bench bench_main.cpp)
target_link_libraries(evoloco-bench PRIVATE evolver)
install(TARGETS evoloco-bench RUNTIME DESTINATION bin)
