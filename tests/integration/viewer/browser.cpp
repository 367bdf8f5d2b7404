#include "tests/integration/viewer/browser.h"

#include <atomic>
#include <cstdlib>
#include <regex>
#include <vector>

#include "tests/support/subprocess.h"

namespace evoloco::testing {
namespace {

using namespace std::chrono_literals;

BrowserRun run_chromium(std::vector<std::string> extra, const std::string& url,
                        const std::filesystem::path& scratch) {
  static std::atomic<int> runs{0};
  const auto n = std::to_string(++runs);
  const auto profile = scratch / ("chromium-profile-" + n);
  std::filesystem::create_directories(profile);
  // The flags of /work/.library/env/machines/cpp.md: root needs --no-sandbox; no background
  // networking (the machine has no network); software WebGL through SwiftShader.
  std::vector<std::string> argv{chromium()->string(),
                                "--headless",
                                "--no-sandbox",
                                "--disable-gpu",
                                "--enable-unsafe-swiftshader",
                                "--disable-quic",
                                "--no-first-run",
                                "--disable-background-networking",
                                "--disable-component-update",
                                "--disable-sync",
                                "--disable-dev-shm-usage",
                                "--user-data-dir=" + profile.string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back(url);
  const auto out_file = scratch / ("chromium-" + n + ".txt");
  Subprocess p(argv, out_file);
  BrowserRun r;
  r.status = p.wait_for(120s).value_or(-1);
  r.output = read_text(out_file);
  return r;
}

}  // namespace

std::optional<std::filesystem::path> chromium() {
  if (const char* env = std::getenv("EVOLOCO_CHROMIUM"); env && *env)
    return std::filesystem::path(env);
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (std::filesystem::exists(p)) return std::filesystem::path(p);
  }
  return std::nullopt;
}

BrowserRun dump_dom(const std::string& url, int budget_ms, const std::filesystem::path& scratch) {
  return run_chromium({"--dump-dom", "--virtual-time-budget=" + std::to_string(budget_ms)}, url,
                      scratch);
}

BrowserRun screenshot(const std::string& url, const std::filesystem::path& png, int budget_ms,
                      const std::filesystem::path& scratch, int width, int height) {
  std::filesystem::remove(png);
  return run_chromium({"--screenshot=" + png.string(),
                       "--window-size=" + std::to_string(width) + "," + std::to_string(height),
                       "--hide-scrollbars", "--virtual-time-budget=" + std::to_string(budget_ms)},
                      url, scratch);
}

std::map<std::string, std::string> body_data(const std::string& dom) {
  std::map<std::string, std::string> out;
  std::smatch body;
  if (!std::regex_search(dom, body, std::regex("<body([^>]*)>"))) return out;
  const std::string attrs = body[1];
  const std::regex attr(R"re((data-[a-z0-9-]+)="([^"]*)")re");
  for (auto it = std::sregex_iterator(attrs.begin(), attrs.end(), attr);
       it != std::sregex_iterator(); ++it) {
    out[(*it)[1]] = (*it)[2];
  }
  return out;
}

std::filesystem::path figures_dir() {
  if (const char* env = std::getenv("EVOLOCO_FIGURES_DIR"); env && *env) {
    std::filesystem::create_directories(env);
    return env;
  }
  return std::filesystem::temp_directory_path();
}

}  // namespace evoloco::testing
