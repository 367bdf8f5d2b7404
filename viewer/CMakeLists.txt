# viewer: the 3D viewer in the browser. Library (robot and frame JSON, the self-contained page,
# replays from logs, the live HTTP + WebSocket server) and the thin evoloco-viewer process.
#
# three.js comes from npm, pinned by web/package-lock.json and installed by scripts/setup
# (`npm ci` in viewer/web). The build only copies the pinned file into the page: npm never runs
# here. Without web/node_modules the viewer is skipped with a warning (EVOLOCO_VIEWER=AUTO), or
# the configure stops (EVOLOCO_VIEWER=ON, as scripts/test sets it).
if(EVOLOCO_VIEWER STREQUAL "OFF")
  return()
endif()
set(THREE_JS ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/three/build/three.module.min.js)
if(NOT EXISTS ${THREE_JS})
  set(_msg "viewer: ${THREE_JS} is missing: run scripts/setup (it runs `npm ci` in viewer/web)")
  if(EVOLOCO_VIEWER STREQUAL "ON")
    message(FATAL_ERROR "${_msg}")
  endif()
  message(WARNING "${_msg}; evoloco-viewer and `evoloco-log view` are not built")
  return()
endif()

find_package(nlohmann_json 3.10 REQUIRED)

# The page's files, embedded in the library as string literals (regenerated when one changes).
set(VIEWER_ASSETS
  three_js=${THREE_JS}
  page_html=${CMAKE_CURRENT_SOURCE_DIR}/web/page.html
  viewer_css=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.css
  viewer_js=${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js)
set(_asset_files "")
foreach(a ${VIEWER_ASSETS})
  string(REGEX REPLACE "^[^=]*=" "" f "${a}")
  list(APPEND _asset_files ${f})
endforeach()
set(ASSETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/page_assets_data.cpp)
string(REPLACE ";" "|" _assets_arg "${VIEWER_ASSETS}")
add_custom_command(
  OUTPUT ${ASSETS_CPP}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${ASSETS_CPP}" "-DASSETS=${_assets_arg}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  DEPENDS ${_asset_files} ${CMAKE_CURRENT_SOURCE_DIR}/embed_assets.cmake
  VERBATIM
  COMMENT "viewer: embedding three.js (pinned by viewer/web/package-lock.json) and the page")

file(GLOB VIEWER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER VIEWER_SOURCES EXCLUDE REGEX "(/|_)main\\.cpp$")
add_library(viewer STATIC ${VIEWER_SOURCES} ${ASSETS_CPP})
target_link_libraries(viewer PUBLIC core logger nlohmann_json::nlohmann_json Threads::Threads)
# Boost.Beast and Boost.Asio are header-only in Debian's Boost 1.74 (libboost-dev).
target_compile_definitions(viewer PUBLIC BOOST_ASIO_NO_DEPRECATED)

add_executable(evoloco-viewer main.cpp)
target_link_libraries(evoloco-viewer PRIVATE viewer)
# `evoloco-log view` builds replay pages with this library.
target_link_libraries(evoloco-log PRIVATE viewer)
target_compile_definitions(evoloco-log PRIVATE EVOLOCO_HAVE_VIEWER=1)
install(TARGETS evoloco-viewer RUNTIME DESTINATION bin)
