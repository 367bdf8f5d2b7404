#pragma once
// Headless Chromium for the viewer tests (Debian's chromium, software WebGL): the DOM after
// the page's scripts ran, a screenshot, and the data-* attributes the page puts on <body>.
#include <chrono>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

namespace evoloco::testing {

/// $EVOLOCO_CHROMIUM, else /usr/bin/chromium; nullopt when not installed.
std::optional<std::filesystem::path> chromium();

struct BrowserRun {
  int status = -1;     // exit status, -1 on timeout
  std::string output;  // stdout (the DOM with --dump-dom) and stderr
};

/// Loads url, lets its timers and animation frames run for budget_ms of virtual time, and
/// returns the DOM. scratch: a directory for the browser's profile and output.
BrowserRun dump_dom(const std::string& url, int budget_ms, const std::filesystem::path& scratch);
/// Same, and writes a PNG of the window (width x height) to png.
BrowserRun screenshot(const std::string& url, const std::filesystem::path& png, int budget_ms,
                      const std::filesystem::path& scratch, int width = 1280, int height = 800);

/// A screenshot taken over the DevTools protocol once `ready_js` (a JavaScript expression) is
/// true in the page, so it shows what a person sees after the page has drawn its frames
/// (--screenshot cannot wait for a WebSocket, and under virtual time WebGL is not composited).
/// Returns "" on success, else what went wrong.
std::string screenshot_when(const std::string& url, const std::string& ready_js,
                            const std::filesystem::path& png, std::chrono::milliseconds timeout,
                            const std::filesystem::path& scratch, int width = 1280,
                            int height = 800);

/// The data-* attributes of the first <body> tag ("data-frames" -> "90"); empty when none.
std::map<std::string, std::string> body_data(const std::string& dom);

/// Where screenshots go: $EVOLOCO_FIGURES_DIR (created), else the system temp dir.
std::filesystem::path figures_dir();

}  // namespace evoloco::testing
