#pragma once
// One self-contained HTML page: three.js, the viewer's script and style and the page's data
// are all inlined, so it opens from a file with no server and fetches nothing.
//
//   const std::string html = build_page({{"mode", "replay"}, {"robot", ...}, {"frames", ...}});
//
// The config object is what viewer/web/viewer.js reads (docs/viewer.md):
//   mode "live" | "replay"; title; robot (robot_json); frames (replay); archive (archive_json
//   or null); rate_hz; source (what the data came from).
#include <nlohmann/json.hpp>

#include <string>

namespace evoloco {

/// The page for `config`. Throws std::runtime_error when an embedded file would end the
/// <script> element it is placed in.
std::string build_page(const nlohmann::json& config);

/// JSON text safe inside <script>: every '<' written as \u003c (it only occurs in strings).
std::string script_safe_json(const nlohmann::json& value);

/// Text with & < > " escaped, for the <title>.
std::string html_escape(const std::string& text);

}  // namespace evoloco
