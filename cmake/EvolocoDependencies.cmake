# Third-party dependencies, all from Debian packages (see scripts/setup and docs/architecture.md).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)

# LCM 1.3.1 ships no CMake config; its .pc needs glib's headers (libglib2.0-dev).
pkg_check_modules(LCM REQUIRED IMPORTED_TARGET lcm)
# libsodium 1.0.18: crypto_auth (HMAC-SHA-512-256) for authenticated commands.
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
# ODE 0.16 (Debian: double precision).
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
# urdfdom installs no version file: no version here.
find_package(urdfdom REQUIRED)

# KDL gives only a plain library name: wrap it in an interface target.
find_package(orocos_kdl REQUIRED)
if(NOT TARGET evoloco::kdl)
  add_library(evoloco_kdl INTERFACE)
  target_include_directories(evoloco_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
  target_link_libraries(evoloco_kdl INTERFACE ${orocos_kdl_LIBRARIES} Eigen3::Eigen)
  add_library(evoloco::kdl ALIAS evoloco_kdl)
endif()

find_program(LCM_GEN lcm-gen REQUIRED)
find_package(Java COMPONENTS Development)
find_file(LCM_JAR lcm.jar PATHS /usr/share/java NO_DEFAULT_PATH)

if(EVOLOCO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
endif()
