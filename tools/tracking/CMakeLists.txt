# Batch tracking: the controller and the simulator libraries coupled in one process.
add_library(tracking STATIC batch_tracker.cpp)
target_link_libraries(tracking PUBLIC controller simulator)
add_executable(evoloco-track track_main.cpp)
target_link_libraries(evoloco-track PRIVATE tracking)
