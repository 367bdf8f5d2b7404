# core: the library every process shares (config, transport, robot model, SRBD model, policy,
# archive format). Sources are grouped by topic in subfolders.
find_library(CONSOLE_BRIDGE_LIB console_bridge REQUIRED)

file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
list(FILTER CORE_SOURCES EXCLUDE REGEX "_main\\.cpp$")
add_library(core STATIC ${CORE_SOURCES})
target_include_directories(core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(core PRIVATE EVOLOCO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(core
  PUBLIC lcmtypes PkgConfig::LCM Eigen3::Eigen Boost::program_options evoloco::kdl
         urdfdom::urdfdom_model Threads::Threads
  PRIVATE ${CONSOLE_BRIDGE_LIB} PkgConfig::SODIUM)

add_executable(evoloco-robot-model robot/robot_model_main.cpp)
target_link_libraries(evoloco-robot-model PRIVATE core)

add_executable(evoloco-lcm-sample transport/lcm_sample_main.cpp)
target_link_libraries(evoloco-lcm-sample PRIVATE core)

add_executable(evoloco-keygen security/keygen_main.cpp)
target_link_libraries(evoloco-keygen PRIVATE core)

add_executable(evoloco-auth-bench security/auth_bench_main.cpp)
target_link_libraries(evoloco-auth-bench PRIVATE core)
