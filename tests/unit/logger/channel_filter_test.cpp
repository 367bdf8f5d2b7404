#include "logger/channel_filter.h"

#include <gtest/gtest.h>

namespace evoloco {
namespace {

TEST(ChannelFilter, DefaultTakesEverything) {
  const ChannelFilter f;
  EXPECT_TRUE(f.accepts("ROBOT_STATE"));
  EXPECT_TRUE(f.accepts("x"));
}

TEST(ChannelFilter, IncludeAndExcludeAreFullMatches) {
  const ChannelFilter f("ROBOT_.*|CONTROLLER_STATUS", "ROBOT_COMMAND");
  EXPECT_TRUE(f.accepts("ROBOT_STATE"));
  EXPECT_TRUE(f.accepts("CONTROLLER_STATUS"));
  EXPECT_FALSE(f.accepts("ROBOT_COMMAND"));
  EXPECT_FALSE(f.accepts("CONTROLLER_STATUS_2"));  // not a full match
  EXPECT_FALSE(f.accepts("MY_ROBOT_STATE"));
  EXPECT_TRUE(f.accepts("ROBOT_COMMAND_sim2"));  // exclude is anchored too
}

TEST(ChannelFilter, BadRegexIsNamed) {
  try {
    ChannelFilter f("ROBOT_(");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("include channel regex 'ROBOT_('"), std::string::npos);
  }
  EXPECT_THROW(ChannelFilter(".*", "[z-a]"), std::invalid_argument);
}

}  // namespace
}  // namespace evoloco
