# The robustness suite: archive cells walked under perturbation scenarios (evoloco-robustness).
add_library(robustness STATIC scenarios.cpp robustness_suite.cpp robustness_options.cpp)
target_link_libraries(robustness PUBLIC tracking nlohmann_json::nlohmann_json)
add_executable(evoloco-robustness robustness_main.cpp)
target_link_libraries(evoloco-robustness PRIVATE robustness)
