cmake_minimum_required(VERSION 3.20)
project(evoloco VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(EVOLOCO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(EVOLOCO_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
option(EVOLOCO_BUILD_TESTS "Build the tests" ON)
# The browser viewer needs three.js from npm (scripts/setup runs `npm ci` in viewer/web).
# AUTO: build it when three.js is installed, else warn and skip; ON: require it; OFF: skip.
set(EVOLOCO_VIEWER AUTO CACHE STRING "Build evoloco-viewer and evoloco-log view (AUTO, ON, OFF)")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false "may be used uninitialized" inside its own AVX-512 intrinsics when
  # Eigen's vectorised kernels are inlined (-march=native on AVX-512 machines).
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(EVOLOCO_NATIVE)
  add_compile_options(-march=native)
endif()
if(EVOLOCO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's vptr check miscompiles a call through a pointer to member function of a
    # non-polymorphic class (LCM's untyped subscribe: lcm-cpp-impl.hpp, cb_func): it reads the
    # wrong address and crashes a correct program. docs/fuzzing.md has the five-line reproducer;
    # clang's vptr check passes the same code.
    add_compile_options(-fno-sanitize=vptr)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(EvolocoDependencies)

# Where programs find the project's files (configs, URDF) when no path is given.
set(EVOLOCO_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

enable_testing()

# Modules, in dependency order. A folder is a module; each has its own CMakeLists.txt.
foreach(module lcmtypes core evolver simulator controller logger viewer tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()

if(EVOLOCO_BUILD_TESTS)
  add_subdirectory(tests)
endif()

install(DIRECTORY config/ DESTINATION share/evoloco/config)
