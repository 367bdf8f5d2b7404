#include "tests/integration/viewer/browser.h"

#include <atomic>
#include <cstdlib>
#include <regex>
#include <vector>

#include <nlohmann/json.hpp>

#include <fstream>
#include <thread>

#include "tests/support/beast_client.h"
#include "tests/support/subprocess.h"

namespace evoloco::testing {
namespace {

using namespace std::chrono_literals;

// Chromium's own temporary directory (org.chromium.Chromium.*, which holds its singleton
// socket) outlives a browser stopped by a signal: give it one that the test removes. Its path
// stays short (a UNIX socket path has at most 107 characters), so not inside the scratch.
std::vector<std::string> chromium_argv(const std::filesystem::path& profile,
                                       const ScratchDir& tmp) {
  // The flags of /work/.library/env/machines/cpp.md: root needs --no-sandbox; no background
  // networking (the machine has no network); software WebGL through SwiftShader.
  std::vector<std::string> argv{"/usr/bin/env",
                                "TMPDIR=" + tmp.path().string(),
                                chromium()->string(),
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
  return argv;
}

BrowserRun run_chromium(std::vector<std::string> extra, const std::string& url,
                        const std::filesystem::path& scratch) {
  static std::atomic<int> runs{0};
  const auto n = std::to_string(++runs);
  const auto profile = scratch / ("chromium-profile-" + n);
  std::filesystem::create_directories(profile);
  const ScratchDir tmp("cr");
  auto argv = chromium_argv(profile, tmp);
  argv.insert(argv.end(), extra.begin(), extra.end());
  argv.push_back(url);
  const auto out_file = scratch / ("chromium-" + n + ".txt");
  Subprocess p(argv, out_file);
  BrowserRun r;
  r.status = p.wait_for(120s).value_or(-1);
  r.output = read_text(out_file);
  return r;
}

std::string base64_decode(const std::string& in) {
  std::string out;
  int value = 0, bits = -8;
  for (const unsigned char c : in) {
    int d;
    if (c >= 'A' && c <= 'Z')
      d = c - 'A';
    else if (c >= 'a' && c <= 'z')
      d = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      d = c - '0' + 52;
    else if (c == '+')
      d = 62;
    else if (c == '/')
      d = 63;
    else
      continue;  // '=' and line breaks
    value = (value << 6) | d;
    bits += 6;
    if (bits >= 0) {
      out.push_back(static_cast<char>((value >> bits) & 0xff));
      bits -= 8;
    }
  }
  return out;
}

}  // namespace

std::string screenshot_when(const std::string& url, const std::string& ready_js,
                            const std::filesystem::path& png, std::chrono::milliseconds timeout,
                            const std::filesystem::path& scratch, int width, int height) {
  const auto profile = scratch / "chromium-profile-cdp";
  std::filesystem::create_directories(profile);
  const ScratchDir tmp("cr");  // outlives the browser below
  auto argv = chromium_argv(profile, tmp);
  argv.push_back("--remote-debugging-port=0");
  argv.push_back("--window-size=" + std::to_string(width) + "," + std::to_string(height));
  argv.push_back("--hide-scrollbars");
  argv.push_back("about:blank");
  Subprocess browser(argv, scratch / "chromium-cdp.txt");
  // Chromium writes its DevTools port into the profile.
  int port = 0;
  if (!eventually(
          [&] {
            std::ifstream f(profile / "DevToolsActivePort");
            return static_cast<bool>(f >> port) && port > 0;
          },
          60s)) {
    return "no DevToolsActivePort: " + read_text(scratch / "chromium-cdp.txt").substr(0, 2000);
  }
  try {
    std::string page_ws;
    eventually(
        [&] {
          const auto list = nlohmann::json::parse(http_request(port, "/json/list").body);
          for (const auto& t : list) {
            if (t.value("type", "") == "page") {
              page_ws = t.at("webSocketDebuggerUrl");
              return true;
            }
          }
          return false;
        },
        20s);
    if (page_ws.empty()) return "no page target";
    const auto path = page_ws.substr(page_ws.find('/', std::string("ws://").size()));
    WsClient cdp(static_cast<uint16_t>(port), path);
    int id = 0;
    const auto call = [&](const std::string& method, nlohmann::json params) {
      const int my_id = ++id;
      cdp.send(
          nlohmann::json{{"id", my_id}, {"method", method}, {"params", std::move(params)}}.dump());
      while (true) {
        const auto m = cdp.read(60s);
        if (!m) throw std::runtime_error("no answer to " + method);
        auto j = nlohmann::json::parse(*m);
        if (j.value("id", 0) == my_id) {
          if (j.contains("error")) throw std::runtime_error(method + ": " + j.at("error").dump());
          return j.at("result");
        }
      }
    };
    call("Emulation.setDeviceMetricsOverride",
         {{"width", width}, {"height", height}, {"deviceScaleFactor", 1}, {"mobile", false}});
    call("Page.navigate", {{"url", url}});
    const auto ready = eventually(
        [&] {
          const auto r =
              call("Runtime.evaluate", {{"expression", ready_js}, {"returnByValue", true}});
          return r.contains("result") && r.at("result").value("value", false) == true;
        },
        timeout);
    if (!ready) return "the page did not get ready (" + ready_js + ")";
    std::this_thread::sleep_for(1s);  // a few more frames drawn
    const auto shot = call("Page.captureScreenshot", {{"format", "png"}});
    std::ofstream(png, std::ios::binary) << base64_decode(shot.at("data").get<std::string>());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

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
