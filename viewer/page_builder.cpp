#include "viewer/page_builder.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string_view>

#include "viewer/page_assets.h"

namespace evoloco {
namespace {

// True when `text` holds "</script" or "<!--" (any case), which would end or confuse the
// <script> element the text is inlined in.
bool breaks_script(std::string_view text) {
  for (size_t i = text.find('<'); i != std::string_view::npos; i = text.find('<', i + 1)) {
    const auto rest = text.substr(i, 8);
    std::string lower(rest);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.starts_with("</script") || lower.starts_with("<!--")) return true;
  }
  return false;
}

void replace_once(std::string& page, std::string_view placeholder, std::string_view value) {
  const auto at = page.find(placeholder);
  if (at == std::string::npos) {
    throw std::runtime_error("viewer page template: no placeholder " + std::string(placeholder));
  }
  page.replace(at, placeholder.size(), value);
}

}  // namespace

std::string script_safe_json(const nlohmann::json& value) {
  // Invalid UTF-8 in a logged string (fault_text) is replaced rather than thrown on.
  const std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  for (const char c : text) {
    if (c == '<') {
      out += "\\u003c";
    } else {
      out += c;
    }
  }
  return out;
}

std::string html_escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string build_page(const nlohmann::json& config) {
  const auto three = viewer_asset_three_js();
  const auto script = viewer_asset_viewer_js();
  const auto css = viewer_asset_viewer_css();
  if (breaks_script(three)) throw std::runtime_error("viewer page: three.js contains </script");
  if (breaks_script(script)) throw std::runtime_error("viewer page: viewer.js contains </script");
  std::string page(viewer_asset_page_html());
  // Placeholders are filled in page order, each once, so inserted text is never searched.
  replace_once(page, "{{TITLE}}",
               html_escape(config.value("title", std::string("evoloco viewer"))));
  const auto css_at = page.find("{{CSS}}");
  const auto three_at = page.find("{{THREE}}");
  const auto config_at = page.find("{{CONFIG}}");
  const auto js_at = page.find("{{VIEWER_JS}}");
  if (css_at == std::string::npos || three_at == std::string::npos ||
      config_at == std::string::npos || js_at == std::string::npos || !(css_at < three_at) ||
      !(three_at < config_at) || !(config_at < js_at)) {
    throw std::runtime_error("viewer page template: placeholders missing or out of order");
  }
  std::string out;
  out.reserve(page.size() + three.size() + script.size() + css.size() + (1 << 20));
  out.append(page, 0, css_at);
  out.append(css);
  out.append(page, css_at + 7, three_at - css_at - 7);
  out.append(three);
  out.append(page, three_at + 9, config_at - three_at - 9);
  out.append(script_safe_json(config));
  out.append(page, config_at + 10, js_at - config_at - 10);
  out.append(script);
  out.append(page, js_at + 13, std::string::npos);
  return out;
}

}  // namespace evoloco
