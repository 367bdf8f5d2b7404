# Batch tracking: the controller and the simulator libraries coupled in one process.
add_library(tracking STATIC batch_tracker.cpp track_setup.cpp tracking_files.cpp)
target_link_libraries(tracking PUBLIC controller simulator nlohmann_json::nlohmann_json)
add_executable(evoloco-track track_main.cpp)
target_link_libraries(evoloco-track PRIVATE tracking)
