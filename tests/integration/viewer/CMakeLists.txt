# Viewer integration tests: a lockstep stack (simulator, controller, logger or viewer) over udpm
# inside a private network namespace; the replay page and the live page in headless Chromium
# (label browser too; skipped with a message when chromium is not installed), and the live
# stream read by a Beast WebSocket client.
if(TARGET viewer)
  add_library(browser_support STATIC browser.cpp)
  target_link_libraries(browser_support PUBLIC test_support viewer)
  # Makes the figures in docs/figures/ as the tests take theirs (docs/viewer.md).
  add_executable(viewer_screenshot viewer_screenshot.cpp)
  target_link_libraries(viewer_screenshot PRIVATE browser_support)
  set_target_properties(viewer_screenshot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

  evoloco_add_test(viewer_browser_test SOURCES viewer_browser_test.cpp
                   LIBS viewer browser_support LABEL integration NETNS TIMEOUT 240)
  set_property(TEST viewer_browser_test APPEND PROPERTY LABELS browser)
  # Without chromium the tests call GTEST_SKIP with a message: ctest reports them as skipped.
  set_property(TEST viewer_browser_test PROPERTY SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
  set_property(TEST viewer_browser_test APPEND PROPERTY ENVIRONMENT
               "EVOLOCO_FIGURES_DIR=${CMAKE_BINARY_DIR}/figures")
  add_dependencies(viewer_browser_test evoloco-simulator evoloco-controller evoloco-logger
                   evoloco-log evoloco-viewer)

  evoloco_add_test(viewer_live_test SOURCES viewer_live_test.cpp LIBS viewer
                   LABEL integration NETNS TIMEOUT 120)
  add_dependencies(viewer_live_test evoloco-simulator evoloco-controller evoloco-viewer)
endif()
