evoloco_add_test(evolver_process_test SOURCES evolver_process_test.cpp LIBS core LABEL integration
                 NETNS TIMEOUT 300)
# The evolver over Open MPI (mpirun --oversubscribe -np 2 and 3, rank faults, resume).
if(EVOLOCO_HAVE_MPI AND EVOLOCO_MPIRUN)
  evoloco_add_test(evolver_mpi_test SOURCES evolver_mpi_test.cpp LIBS evolver LABEL integration
                   NETNS TIMEOUT 400)
  target_compile_definitions(evolver_mpi_test PRIVATE EVOLOCO_MPIRUN="${EVOLOCO_MPIRUN}")
endif()
