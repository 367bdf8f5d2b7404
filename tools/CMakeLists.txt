# tools: programs around the stack (conformance checker for robot processes, the launcher,
# the timing benchmark, the fault relay and benchmark, hostile traffic, batch tracking and the
# robustness suite).
foreach(tool tracking robustness robot_check launch timing faults hostile mission)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${tool}/CMakeLists.txt)
    add_subdirectory(${tool})
  endif()
endforeach()
