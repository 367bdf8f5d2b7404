# The libFuzzer targets: a project of its own, built with clang++-14 by the main build
# (cmake/EvolocoFuzz.cmake, ExternalProject) since the main build is GCC. It compiles the
# modules under test from their sources with -fsanitize=fuzzer-no-link,address,undefined and
# links each harness <name>_fuzz.cpp with -fsanitize=fuzzer. docs/fuzzing.md says how to add one.
cmake_minimum_required(VERSION 3.20)
project(evoloco_fuzz LANGUAGES C CXX)

if(NOT EVOLOCO_SOURCE_DIR OR NOT EVOLOCO_LCM_INCLUDE_DIR)
  message(FATAL_ERROR "tests/fuzz is built by the main build (EVOLOCO_FUZZ): it needs "
                      "EVOLOCO_SOURCE_DIR and EVOLOCO_LCM_INCLUDE_DIR (lcm-gen's headers)")
endif()
if(NOT EVOLOCO_FUZZ_BIN)
  set(EVOLOCO_FUZZ_BIN ${CMAKE_BINARY_DIR}/bin)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${EVOLOCO_FUZZ_BIN})

set(EVOLOCO_BUILD_TESTS OFF)
list(APPEND CMAKE_MODULE_PATH ${EVOLOCO_SOURCE_DIR}/cmake)
include(EvolocoDependencies)
find_library(CONSOLE_BRIDGE_LIB console_bridge REQUIRED)

# Sanitizers everywhere; UB stops the run (a finding), as does any ASan report.
set(SAN -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
# -O1: the usual fuzzing level (fast to build, fast enough to run, exact stack traces).
add_compile_options(-Wall -Wextra -g -O1 ${SAN} -fsanitize=fuzzer-no-link)
add_link_options(${SAN})

add_library(fuzz_lcmtypes INTERFACE)
target_include_directories(fuzz_lcmtypes SYSTEM INTERFACE ${EVOLOCO_LCM_INCLUDE_DIR})
target_link_libraries(fuzz_lcmtypes INTERFACE PkgConfig::LCM)

# The modules under test, from the project's sources (core/CMakeLists.txt's files but timing/,
# which no decode path reaches).
set(FUZZ_CORE_SOURCES)
foreach(dir archive config robot srbd policy transport security)
  file(GLOB dir_sources CONFIGURE_DEPENDS ${EVOLOCO_SOURCE_DIR}/core/${dir}/*.cpp)
  list(APPEND FUZZ_CORE_SOURCES ${dir_sources})
endforeach()
list(FILTER FUZZ_CORE_SOURCES EXCLUDE REGEX "_main\\.cpp$")
add_library(fuzz_core STATIC ${FUZZ_CORE_SOURCES})
target_include_directories(fuzz_core PUBLIC ${EVOLOCO_SOURCE_DIR})
target_compile_definitions(fuzz_core PRIVATE EVOLOCO_SOURCE_DIR="${EVOLOCO_SOURCE_DIR}")
target_link_libraries(fuzz_core
  PUBLIC fuzz_lcmtypes Eigen3::Eigen Boost::program_options evoloco::kdl urdfdom::urdfdom_model
         Threads::Threads ${CONSOLE_BRIDGE_LIB} PkgConfig::SODIUM)

# Only the evolver and logger files the targets reach (the evaluators are not decode paths).
add_library(fuzz_evolver STATIC
  ${EVOLOCO_SOURCE_DIR}/evolver/evolver_run.cpp ${EVOLOCO_SOURCE_DIR}/evolver/map_elites.cpp
  ${EVOLOCO_SOURCE_DIR}/evolver/map_elites_options.cpp ${EVOLOCO_SOURCE_DIR}/evolver/worker_pool.cpp
  ${EVOLOCO_SOURCE_DIR}/evolver/batch_stream.cpp)
target_link_libraries(fuzz_evolver PUBLIC fuzz_core)
set(FUZZ_LOGGER_SOURCES)
foreach(f log_reader log_summary channel_stats message_types run_info)
  list(APPEND FUZZ_LOGGER_SOURCES ${EVOLOCO_SOURCE_DIR}/logger/${f}.cpp)
endforeach()
add_library(fuzz_logger STATIC ${FUZZ_LOGGER_SOURCES})
target_link_libraries(fuzz_logger PUBLIC fuzz_core)
set_source_files_properties(${EVOLOCO_SOURCE_DIR}/logger/run_info.cpp PROPERTIES
  COMPILE_DEFINITIONS "EVOLOCO_VERSION=\"fuzz\";EVOLOCO_GIT_REVISION=\"fuzz\";EVOLOCO_LCM_VERSION=\"fuzz\"")

# evoloco_fuzz_target(NAME LIBS ...): NAME_fuzz from NAME_fuzz.cpp.
function(evoloco_fuzz_target name)
  add_executable(${name}_fuzz ${name}_fuzz.cpp)
  target_link_libraries(${name}_fuzz PRIVATE ${ARGN})
  target_include_directories(${name}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name}_fuzz PRIVATE EVOLOCO_SOURCE_DIR="${EVOLOCO_SOURCE_DIR}")
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
endfunction()

evoloco_fuzz_target(archive_file fuzz_core)
evoloco_fuzz_target(checkpoint fuzz_evolver)
evoloco_fuzz_target(log_reader fuzz_logger)
evoloco_fuzz_target(config_ini fuzz_evolver)
evoloco_fuzz_target(robot_urdf fuzz_core)
evoloco_fuzz_target(robot_ini fuzz_core)
if(EXISTS ${EVOLOCO_SOURCE_DIR}/core/transport/message_codec.h)
  evoloco_fuzz_target(lcm_messages fuzz_core)
endif()
evoloco_fuzz_target(message_auth fuzz_core)
