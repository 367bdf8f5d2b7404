# hostile: hostile LCM traffic (evoloco-spray) for the hostile-input tests and for checking a
# robot driver.
add_library(hostile STATIC hostile_traffic.cpp)
target_include_directories(hostile PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hostile PUBLIC core lcmtypes)

add_executable(evoloco-spray main.cpp)
target_link_libraries(evoloco-spray PRIVATE hostile)
