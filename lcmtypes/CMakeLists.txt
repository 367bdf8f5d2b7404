# LCM message types of package `evoloco`: C++ headers for every program, a Java jar for lcm-spy.
# Both are custom commands over the .lcm files, so editing a type regenerates them.
file(GLOB LCM_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)

set(LCM_CPP_DIR ${CMAKE_CURRENT_BINARY_DIR}/include)
set(LCM_HEADERS)
foreach(lcm_file ${LCM_FILES})
  get_filename_component(type_name ${lcm_file} NAME_WE)
  list(APPEND LCM_HEADERS ${LCM_CPP_DIR}/evoloco/${type_name}.hpp)
endforeach()

add_custom_command(
  OUTPUT ${LCM_HEADERS}
  COMMAND ${LCM_GEN} --cpp --cpp-hpath ${LCM_CPP_DIR} ${LCM_FILES}
  DEPENDS ${LCM_FILES}
  COMMENT "lcm-gen: C++ headers for the evoloco LCM types")
# Bounds checks for untrusted bytes, one walk per type, from the same .lcm files
# (core/transport/message_codec.h runs them before lcm-gen's decoder).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(LCM_WIRE_CHECKS ${LCM_CPP_DIR}/evoloco/wire_checks.hpp)
add_custom_command(
  OUTPUT ${LCM_WIRE_CHECKS}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_wire_checks.py ${LCM_WIRE_CHECKS}
          ${LCM_FILES}
  DEPENDS ${LCM_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/gen_wire_checks.py ${LCM_HEADERS}
  COMMENT "gen_wire_checks.py: bounds checks for the evoloco LCM types")
add_custom_target(lcmtypes_cpp DEPENDS ${LCM_HEADERS} ${LCM_WIRE_CHECKS})

add_library(lcmtypes INTERFACE)
add_dependencies(lcmtypes lcmtypes_cpp)
target_include_directories(lcmtypes SYSTEM INTERFACE ${LCM_CPP_DIR})
target_include_directories(lcmtypes INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(lcmtypes INTERFACE PkgConfig::LCM)

if(Java_JAVAC_EXECUTABLE AND Java_JAR_EXECUTABLE AND LCM_JAR)
  set(LCM_JAVA_DIR ${CMAKE_CURRENT_BINARY_DIR}/java)
  set(LCM_CLASS_DIR ${CMAKE_CURRENT_BINARY_DIR}/classes)
  set(LCM_JAVA_FILES)
  foreach(lcm_file ${LCM_FILES})
    get_filename_component(type_name ${lcm_file} NAME_WE)
    list(APPEND LCM_JAVA_FILES ${LCM_JAVA_DIR}/evoloco/${type_name}.java)
  endforeach()
  set(LCM_TYPES_JAR ${CMAKE_BINARY_DIR}/share/java/evoloco_lcmtypes.jar)
  add_custom_command(
    OUTPUT ${LCM_TYPES_JAR}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${LCM_JAVA_DIR} ${LCM_CLASS_DIR}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LCM_JAVA_DIR} ${LCM_CLASS_DIR}
            ${CMAKE_BINARY_DIR}/share/java
    COMMAND ${LCM_GEN} --java --jpath ${LCM_JAVA_DIR} ${LCM_FILES}
    COMMAND ${Java_JAVAC_EXECUTABLE} -nowarn -cp ${LCM_JAR} -d ${LCM_CLASS_DIR} ${LCM_JAVA_FILES}
    COMMAND ${Java_JAR_EXECUTABLE} cf ${LCM_TYPES_JAR} -C ${LCM_CLASS_DIR} .
    DEPENDS ${LCM_FILES}
    COMMENT "lcm-gen + javac: ${LCM_TYPES_JAR} for lcm-spy")
  add_custom_target(lcmtypes_jar ALL DEPENDS ${LCM_TYPES_JAR})
  install(FILES ${LCM_TYPES_JAR} DESTINATION share/java)
else()
  message(WARNING "No javac/jar or lcm.jar: the lcm-spy types jar is not built")
endif()
