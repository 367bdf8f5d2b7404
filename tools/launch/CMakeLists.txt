# launch: starts the stack's processes from one INI file, prefixes their output, stops them.
add_library(launch STATIC supervisor.cpp launch_config.cpp)
target_include_directories(launch PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(launch PUBLIC core)

add_executable(evoloco-launch main.cpp)
target_link_libraries(evoloco-launch PRIVATE launch core)
target_compile_definitions(evoloco-launch PRIVATE EVOLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
