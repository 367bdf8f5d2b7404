# simulator: the ODE full-body robot behind the hardware contract (library + process + benchmark).
add_library(simulator STATIC
  ode_world.cpp
  simulator.cpp
  simulator_options.cpp
  sim_node.cpp
  sim_bench.cpp)
target_include_directories(simulator PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(simulator PUBLIC core PkgConfig::ODE urdfdom::urdfdom_model)

add_executable(evoloco-simulator main.cpp)
target_link_libraries(evoloco-simulator PRIVATE simulator)

add_executable(evoloco-sim-bench bench_main.cpp)
target_link_libraries(evoloco-sim-bench PRIVATE simulator)
