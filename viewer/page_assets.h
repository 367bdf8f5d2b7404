#pragma once
// The page's files, embedded at build time (viewer/embed_assets.cmake): three.js as pinned by
// viewer/web/package-lock.json, and the page's own HTML, CSS and JavaScript (viewer/web/).
#include <string_view>

namespace evoloco {

std::string_view viewer_asset_three_js();
std::string_view viewer_asset_page_html();
std::string_view viewer_asset_viewer_css();
std::string_view viewer_asset_viewer_js();

}  // namespace evoloco
