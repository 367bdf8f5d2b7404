# logger: recorder (evoloco-logger), and the log tools (evoloco-log replay|export|stats|verify).
file(GLOB LOGGER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER LOGGER_SOURCES EXCLUDE REGEX "_main\\.cpp$")
add_library(logger STATIC ${LOGGER_SOURCES})
target_link_libraries(logger PUBLIC core)

# Versions recorded in every log's run info (configure time).
find_package(Git QUIET)
set(EVOLOCO_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
                  OUTPUT_VARIABLE EVOLOCO_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/run_info.cpp PROPERTIES COMPILE_DEFINITIONS
  "EVOLOCO_VERSION=\"${PROJECT_VERSION}\";EVOLOCO_GIT_REVISION=\"${EVOLOCO_GIT_REVISION}\";EVOLOCO_LCM_VERSION=\"${LCM_VERSION}\"")

add_executable(evoloco-logger logger_main.cpp)
target_link_libraries(evoloco-logger PRIVATE logger)
add_executable(evoloco-log log_tool_main.cpp)
target_link_libraries(evoloco-log PRIVATE logger controller_log_producer)
install(TARGETS evoloco-logger evoloco-log RUNTIME DESTINATION bin)
