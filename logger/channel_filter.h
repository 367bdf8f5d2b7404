#pragma once
// Which channels to record, replay or export: a channel is taken when it fully matches the
// include regex and does not fully match the exclude regex (ECMAScript syntax; LCM's own
// channel regexes are anchored the same way). An empty exclude excludes nothing.
//
//   ChannelFilter f("ROBOT_.*", "ROBOT_COMMAND");   // f.accepts("ROBOT_STATE") == true
#include <regex>
#include <string>

namespace evoloco {

class ChannelFilter {
 public:
  /// Throws std::invalid_argument naming the bad regex.
  explicit ChannelFilter(const std::string& include = ".*", const std::string& exclude = "");
  bool accepts(const std::string& channel) const;
  const std::string& include() const { return include_text_; }
  const std::string& exclude() const { return exclude_text_; }

 private:
  std::string include_text_;
  std::string exclude_text_;
  std::regex include_;
  std::regex exclude_;
};

}  // namespace evoloco
