#include "core/config/option_error_text.h"

#include <boost/program_options/cmdline.hpp>

#include <cstdio>
#include <map>
#include <utility>

namespace evoloco {
namespace po = boost::program_options;

namespace {

// Reads the error's protected template inputs; a pointer to a member inherited from the base
// may be applied to any base object, so no copy or cast of the thrown error is needed.
struct ErrorFields : po::error_with_option_name {
  using Substitutions = std::map<std::string, std::string>;
  using Defaults = std::map<std::string, std::pair<std::string, std::string>>;
  static const Substitutions& substitutions(const po::error_with_option_name& e) {
    return e.*(&ErrorFields::m_substitutions);
  }
  static const Defaults& defaults(const po::error_with_option_name& e) {
    return e.*(&ErrorFields::m_substitution_defaults);
  }
  static int style(const po::error_with_option_name& e) {
    return e.*(&ErrorFields::m_option_style);
  }
};

std::string printable(const std::string& s) {
  std::string out;
  for (const unsigned char c : s) {
    if (c < 0x20 || c == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

// Replaces every `from` in text by `to`, scanning on after each insertion (never inside it).
void replace_once_each(std::string& text, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (auto pos = text.find(from); pos != std::string::npos; pos = text.find(from, pos)) {
    text.replace(pos, from.size(), to);
    pos += to.size();
  }
}

// Boost's own prefix rule (errors.cpp, get_canonical_option_prefix), for the styles it names.
std::string prefix_for(int style) {
  switch (style) {
    case po::command_line_style::allow_dash_for_short:
      return "-";
    case po::command_line_style::allow_slash_for_short:
      return "/";
    case po::command_line_style::allow_long_disguise:
      return "-";
    case po::command_line_style::allow_long:
      return "--";
    default:
      return "";
  }
}

// "--foo" -> "foo", as Boost strips an option token.
std::string strip_prefixes(const std::string& token) {
  const auto i = token.find_first_not_of("-/");
  return i == std::string::npos ? token : token.substr(i);
}

// Boost's get_canonical_option_name: the option as the user wrote it for its style.
std::string canonical_name(std::map<std::string, std::string>& subs, int style) {
  const std::string& option = subs["option"];
  const std::string& token = subs["original_token"];
  if (option.empty()) return token;
  if (style == po::command_line_style::allow_long ||
      style == po::command_line_style::allow_long_disguise) {
    return prefix_for(style) + strip_prefixes(option);
  }
  const std::string stripped = strip_prefixes(token);
  if (style != 0 && !stripped.empty()) return prefix_for(style) + stripped[0];
  return strip_prefixes(option);
}

}  // namespace

std::string option_error_text(const po::error& e) {
  const auto* named = dynamic_cast<const po::error_with_option_name*>(&e);
  if (!named) return printable(e.what());  // a plain runtime_error text: nothing substituted

  auto subs = ErrorFields::substitutions(*named);
  const int style = ErrorFields::style(*named);
  subs["prefix"] = prefix_for(style);
  subs["canonical_option"] = canonical_name(subs, style);

  std::string text = named->m_error_template;
  // Defaults are Boost's own phrases for a missing value: they hold no input.
  for (const auto& [name, from_to] : ErrorFields::defaults(*named)) {
    const auto it = subs.find(name);
    if (it == subs.end() || it->second.empty())
      replace_once_each(text, from_to.first, from_to.second);
  }
  // One pass over the template: a placeholder's value is copied, never searched again.
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto close = text[i] == '%' ? text.find('%', i + 1) : std::string::npos;
    if (close != std::string::npos) {
      const auto it = subs.find(text.substr(i + 1, close - i - 1));
      if (it != subs.end()) {
        out += printable(it->second);
        i = close + 1;
        continue;
      }
    }
    out += text[i++];
  }
  return out;
}

}  // namespace evoloco
