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
find_package(nlohmann_json 3 REQUIRED)  # every JSON file (robustness.json, ...)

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

# nlohmann-json 3.11 (header only): every JSON file the project writes or reads.
if(NOT TARGET nlohmann_json::nlohmann_json)
  find_package(nlohmann_json 3.11 REQUIRED)
endif()

# Open MPI (libopenmpi-dev) for the evolver over many processes: on when found (EVOLOCO_MPI),
# a build without it runs one process as before.
option(EVOLOCO_MPI "Build evoloco-evolver with MPI when an MPI is found" ON)
if(EVOLOCO_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    message(STATUS "evoloco: MPI found (${MPI_CXX_LIBRARIES}): evoloco-evolver runs under mpirun")
  else()
    message(STATUS "evoloco: no MPI found: evoloco-evolver is built for one process")
  endif()
endif()
set(EVOLOCO_HAVE_MPI OFF)
if(EVOLOCO_MPI AND MPI_CXX_FOUND)
  set(EVOLOCO_HAVE_MPI ON)
endif()
find_program(EVOLOCO_MPIRUN NAMES mpirun mpiexec)
