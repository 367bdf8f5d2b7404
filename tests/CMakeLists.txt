# Tests: unit/ (one process, memq:// LCM), integration/ (several processes over udpm inside a
# private network namespace), timing/ (soft-real-time figures; assert only robust properties).
include(GoogleTest)

# evoloco_add_test(NAME SOURCES ... LIBS ... LABEL unit|integration|timing [NETNS] [TIMEOUT s])
# NETNS runs the whole test binary inside scripts/netns-run (needs root and unshare).
function(evoloco_add_test name)
  cmake_parse_arguments(T "NETNS" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} test_support GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  if(T_NETNS)
    add_test(NAME ${name} COMMAND ${PROJECT_SOURCE_DIR}/scripts/netns-run $<TARGET_FILE:${name}>)
    set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
                         ENVIRONMENT "EVOLOCO_BIN_DIR=${CMAKE_BINARY_DIR}/bin")
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
                         ENVIRONMENT "EVOLOCO_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
                         DISCOVERY_TIMEOUT 30)
  endif()
endfunction()

add_subdirectory(support)
foreach(dir unit integration timing)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

include(EvolocoFuzz)  # tests/fuzz: libFuzzer targets built with clang++-14 (label fuzz)
