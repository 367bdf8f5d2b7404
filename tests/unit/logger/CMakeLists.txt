# Logger unit tests: memq:// LCM and files in scratch directories.
add_library(logger_test_samples STATIC sample_messages.cpp)
target_link_libraries(logger_test_samples PUBLIC lcmtypes)
target_include_directories(logger_test_samples PUBLIC ${PROJECT_SOURCE_DIR})

foreach(unit message_types channel_filter channel_stats message_ring log_reader log_writer
             csv_export recorder replay verify message_schema)
  evoloco_add_test(${unit}_test SOURCES ${unit}_test.cpp LIBS logger logger_test_samples
                   LABEL unit TIMEOUT 60)
endforeach()
