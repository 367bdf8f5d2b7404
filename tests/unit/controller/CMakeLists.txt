evoloco_add_test(swing_spline_test SOURCES swing_spline_test.cpp LIBS controller LABEL unit)
evoloco_add_test(bounded_least_squares_test SOURCES bounded_least_squares_test.cpp LIBS controller LABEL unit)
evoloco_add_test(wbik_test SOURCES wbik_test.cpp LIBS controller LABEL unit)
evoloco_add_test(impedance_test SOURCES impedance_test.cpp LIBS controller LABEL unit)
