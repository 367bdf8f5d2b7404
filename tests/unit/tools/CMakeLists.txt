# tools unit tests: hostile traffic generation.
evoloco_add_test(hostile_traffic_unit_test SOURCES hostile_traffic_test.cpp
                 LIBS hostile logger_test_samples LABEL unit)
