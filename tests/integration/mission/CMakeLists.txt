# Driving: continuous walks, switches at cycle boundaries, heading hold, goto, fall recovery,
# on the real ODE robot coupled in process (evoloco-mission's library) with an evolved archive.
evoloco_add_test(mission_test SOURCES mission_test.cpp LIBS mission LABEL integration TIMEOUT 400)
add_dependencies(mission_test evoloco-evolver)
