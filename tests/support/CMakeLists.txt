add_library(test_support STATIC subprocess.cpp archive_fixture.cpp)
target_include_directories(test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_support PUBLIC
  EVOLOCO_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}" EVOLOCO_TEST_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
target_link_libraries(test_support PUBLIC core PkgConfig::LCM)
