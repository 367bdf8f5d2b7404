# libFuzzer targets (tests/fuzz, docs/fuzzing.md). The main build is GCC; libFuzzer needs clang,
# so the fuzz targets are a second CMake project (tests/fuzz) configured and built with
# clang++-14 as an ExternalProject of this build. ctest here runs them (label `fuzz`): each target
# for a short, bounded time, and a replay of its seed corpus and regression inputs.
#
#   EVOLOCO_FUZZ             ON when clang++-14 and libFuzzer are found (default), OFF to skip
#   EVOLOCO_FUZZ_SECONDS     seconds each target fuzzes in ctest (default 10)
include_guard(GLOBAL)

find_program(EVOLOCO_FUZZ_CXX NAMES clang++-14 DOC "clang++ with libFuzzer for the fuzz targets")
find_program(EVOLOCO_FUZZ_CC NAMES clang-14 DOC "clang for the fuzz targets' C check")
set(_fuzz_found OFF)
if(EVOLOCO_FUZZ_CXX)
  # libFuzzer ships in libclang-rt-14-dev: check that -fsanitize=fuzzer links.
  set(_probe_dir ${CMAKE_BINARY_DIR}/CMakeFiles/fuzz-probe)
  file(WRITE ${_probe_dir}/probe.cpp
       "#include <cstddef>\n#include <cstdint>\n"
       "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(
    COMMAND ${EVOLOCO_FUZZ_CXX} -fsanitize=fuzzer,address,undefined ${_probe_dir}/probe.cpp -o
            ${_probe_dir}/probe
    RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(_probe_rc EQUAL 0)
    set(_fuzz_found ON)
  endif()
endif()
option(EVOLOCO_FUZZ "Build the libFuzzer targets with clang++-14 and run them in ctest"
       ${_fuzz_found})
set(EVOLOCO_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs in ctest")

# The message seeds' maker (tests/fuzz/make-seeds runs it; its output is committed).
add_executable(evoloco-fuzz-seeds ${PROJECT_SOURCE_DIR}/tests/fuzz/make_seeds.cpp)
target_link_libraries(evoloco-fuzz-seeds PRIVATE logger logger_test_samples)

if(NOT EVOLOCO_FUZZ)
  return()
endif()
if(NOT _fuzz_found)
  message(FATAL_ERROR "EVOLOCO_FUZZ is ON but clang++-14 with libFuzzer was not found "
                      "(Debian: clang-14 libclang-rt-14-dev; scripts/setup installs them)")
endif()
message(STATUS "Fuzz targets: ${EVOLOCO_FUZZ_CXX} (tests/fuzz, ctest -L fuzz)")

include(ExternalProject)
set(EVOLOCO_FUZZ_BIN ${CMAKE_BINARY_DIR}/fuzz/bin)
set(_launcher_args)
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND _launcher_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
ExternalProject_Add(fuzz_targets
  SOURCE_DIR ${PROJECT_SOURCE_DIR}/tests/fuzz
  BINARY_DIR ${CMAKE_BINARY_DIR}/fuzz/build
  INSTALL_COMMAND ""
  BUILD_ALWAYS ON  # its sources are this project's: let its own build decide what is stale
  CMAKE_ARGS
    -DCMAKE_CXX_COMPILER=${EVOLOCO_FUZZ_CXX}
    -DCMAKE_C_COMPILER=${EVOLOCO_FUZZ_CC}
    -DCMAKE_BUILD_TYPE=
    -DEVOLOCO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DEVOLOCO_LCM_INCLUDE_DIR=${CMAKE_BINARY_DIR}/lcmtypes/include
    -DEVOLOCO_FUZZ_BIN=${EVOLOCO_FUZZ_BIN}
    ${_launcher_args}
  DEPENDS lcmtypes_cpp)

# The targets (one harness tests/fuzz/<name>_fuzz.cpp each); seeds in tests/fuzz/corpus/<name>/,
# crash inputs found earlier in tests/fuzz/regressions/<name>/.
set(EVOLOCO_FUZZ_TARGETS archive_file checkpoint log_reader config_ini robot_urdf robot_ini
    message_auth)
if(EXISTS ${PROJECT_SOURCE_DIR}/core/transport/message_codec.h)
  list(APPEND EVOLOCO_FUZZ_TARGETS lcm_messages)
endif()
foreach(t ${EVOLOCO_FUZZ_TARGETS})
  add_test(NAME fuzz.${t}
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run-fuzz fuzz ${EVOLOCO_FUZZ_BIN}/${t}_fuzz
                   ${PROJECT_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/fuzz/work
                   ${EVOLOCO_FUZZ_SECONDS})
  add_test(NAME fuzz.${t}.replay
           COMMAND ${PROJECT_SOURCE_DIR}/tests/fuzz/run-fuzz replay ${EVOLOCO_FUZZ_BIN}/${t}_fuzz
                   ${PROJECT_SOURCE_DIR}/tests/fuzz ${CMAKE_BINARY_DIR}/fuzz/work)
  math(EXPR _timeout "${EVOLOCO_FUZZ_SECONDS} + 60")
  set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT ${_timeout})
  set_tests_properties(fuzz.${t}.replay PROPERTIES LABELS fuzz TIMEOUT 60)
endforeach()
