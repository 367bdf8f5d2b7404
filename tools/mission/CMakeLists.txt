# evoloco-mission: mission plans (walk, goto, stop) on the driven robot, in-process or live.
add_library(mission STATIC mission.cpp robots.cpp)
target_include_directories(mission PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mission PUBLIC controller simulator nlohmann_json::nlohmann_json)
add_executable(evoloco-mission main.cpp)
target_link_libraries(evoloco-mission PRIVATE mission)
