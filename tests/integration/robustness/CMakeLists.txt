evoloco_add_test(robustness_process_test SOURCES robustness_process_test.cpp
                 LIBS core nlohmann_json::nlohmann_json LABEL integration TIMEOUT 400)
add_dependencies(robustness_process_test evoloco-evolver evoloco-robustness evoloco-track)
