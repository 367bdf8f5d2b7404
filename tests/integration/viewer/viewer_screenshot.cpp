// viewer_screenshot URL PNG [READY_JS] [WIDTHxHEIGHT]: a screenshot of a viewer page in headless
// Chromium, taken when READY_JS is true (default: the page has drawn). Makes the figures in
// docs/figures/ the same way the browser tests take theirs.
#include <cstdio>
#include <string>

#include "tests/integration/viewer/browser.h"
#include "tests/support/subprocess.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: viewer_screenshot URL PNG [READY_JS] [WIDTHxHEIGHT]\n");
    return 2;
  }
  if (!evoloco::testing::chromium()) {
    std::fprintf(stderr, "viewer_screenshot: chromium is not installed\n");
    return 2;
  }
  const std::string ready = argc > 3 ? argv[3] : "document.body.dataset.ready === '1'";
  int width = 1280, height = 800;
  if (argc > 4) std::sscanf(argv[4], "%dx%d", &width, &height);
  evoloco::testing::ScratchDir scratch("viewer-screenshot");
  const auto err = evoloco::testing::screenshot_when(
      argv[1], ready, argv[2], std::chrono::seconds(90), scratch.path(), width, height);
  if (!err.empty()) {
    std::fprintf(stderr, "viewer_screenshot: %s\n", err.c_str());
    return 1;
  }
  std::printf("wrote %s\n", argv[2]);
  return 0;
}
