#include "logger/channel_filter.h"

#include <stdexcept>

namespace evoloco {

namespace {
std::regex compile(const std::string& text, const char* what) {
  try {
    return std::regex(text, std::regex::ECMAScript | std::regex::optimize);
  } catch (const std::regex_error& e) {
    throw std::invalid_argument(std::string("bad ") + what + " channel regex '" + text +
                                "': " + e.what());
  }
}
}  // namespace

ChannelFilter::ChannelFilter(const std::string& include, const std::string& exclude)
    : include_text_(include.empty() ? ".*" : include),
      exclude_text_(exclude),
      include_(compile(include_text_, "include")),
      exclude_(compile(exclude.empty() ? "$^" : exclude, "exclude")) {}

bool ChannelFilter::accepts(const std::string& channel) const {
  if (!std::regex_match(channel, include_)) return false;
  return exclude_text_.empty() || !std::regex_match(channel, exclude_);
}

}  // namespace evoloco
