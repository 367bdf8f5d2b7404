evoloco_add_test(evolver_process_test SOURCES evolver_process_test.cpp
                 LIBS core nlohmann_json::nlohmann_json LABEL integration
                 NETNS TIMEOUT 300)
# The evolver process with --evaluator batched / scalar (spawns evoloco-evolver; no LCM).
evoloco_add_test(evolver_evaluator_option_test SOURCES evolver_evaluator_option_test.cpp
                 LIBS evolver test_support LABEL integration TIMEOUT 300)
add_dependencies(evolver_evaluator_option_test evoloco-evolver)
# The evolver over Open MPI (mpirun --oversubscribe -np 2 and 3, rank faults, resume).
if(EVOLOCO_HAVE_MPI AND EVOLOCO_MPIRUN)
  evoloco_add_test(evolver_mpi_test SOURCES evolver_mpi_test.cpp LIBS evolver LABEL integration
                   NETNS TIMEOUT 400)
  target_compile_definitions(evolver_mpi_test PRIVATE EVOLOCO_MPIRUN="${EVOLOCO_MPIRUN}")
endif()
# evoloco-evolver --bench-kernel (the kernel timed in the evolver's process; no LCM).
evoloco_add_test(evolver_bench_kernel_test SOURCES evolver_bench_kernel_test.cpp
                 LIBS evolver test_support LABEL integration TIMEOUT 300)
add_dependencies(evolver_bench_kernel_test evoloco-evolver)
