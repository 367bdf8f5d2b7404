# controller: SRBD reference, swing splines, WBIK on KDL chains, impedance, safety, the loop.
file(GLOB CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER CONTROLLER_SOURCES EXCLUDE REGEX "(/main|_main)\\.cpp$")
add_library(controller STATIC ${CONTROLLER_SOURCES})
target_include_directories(controller PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(controller PUBLIC core)
# The controller side of `evoloco-log verify` (links logger/).
add_subdirectory(log_producer)

add_executable(evoloco-controller main.cpp)
target_link_libraries(evoloco-controller PRIVATE controller)

add_executable(evoloco-select select_main.cpp)
target_link_libraries(evoloco-select PRIVATE controller)
