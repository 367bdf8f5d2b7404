# Viewer unit tests: JSON of the robot and the frames, the page, the live hand-over, and the
# server on a loopback port with a Beast client.
if(TARGET viewer)
  foreach(unit robot_json frame_json page_builder live_frames)
    evoloco_add_test(${unit}_test SOURCES ${unit}_test.cpp LIBS viewer LABEL unit TIMEOUT 60)
  endforeach()
  evoloco_add_test(http_server_test SOURCES http_server_test.cpp LIBS viewer LABEL unit TIMEOUT 60)
endif()
