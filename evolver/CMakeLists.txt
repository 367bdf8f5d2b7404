# evolver: MAP-Elites over SRBD policies, the batch evaluators and the evolver process.
add_library(evolver STATIC
  map_elites.cpp scalar_evaluator.cpp evolver_run.cpp progress_publisher.cpp output_files.cpp)
target_include_directories(evolver PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evolver PUBLIC core)

add_executable(evoloco-evolver evolver_main.cpp)
target_link_libraries(evoloco-evolver PRIVATE evolver)
install(TARGETS evoloco-evolver RUNTIME DESTINATION bin)
