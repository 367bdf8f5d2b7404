// StackProbe on a real in-process LCM (memq://): seq gaps, matching commands to the states they
// answer, the recording window, rejections and watchdog states.
#include "tools/timing/stack_probe.h"

#include <gtest/gtest.h>

namespace evoloco {
namespace {

struct Bus {
  LcmBus bus{{"memq://", ""}};
  StackProbe probe{bus, 100};
  void state(int64_t seq, int32_t flags = 0, int32_t rejected = 0) {
    robot_state_t s{};
    s.seq = seq;
    s.flags = flags;
    s.rejected_stale = rejected;
    bus.publish("ROBOT_STATE", s);
    probe.spin(0);
  }
  void command(int64_t seq, int64_t state_seq) {
    joint_command_t c{};
    c.seq = seq;
    c.state_seq = state_seq;
    bus.publish("ROBOT_COMMAND", c);
    probe.spin(0);
  }
  void status(int32_t faults, const std::string& text = "") {
    controller_status_t s{};
    s.mode = controller_status_t::MODE_STAND;
    s.faults = faults;
    s.fault_text = text;
    bus.publish("CONTROLLER_STATUS", s);
    probe.spin(0);
  }
};

TEST(StackProbe, CountsGapsAndMatchesCommandsToTheirStates) {
  Bus b;
  b.state(0);  // before the window: seen, not counted
  b.command(0, 0);
  b.probe.set_recording(true);
  b.command(1, 0);  // answers a state from before the window: neither a latency nor unmatched
  b.state(1);
  b.command(2, 1);
  b.command(3, 1);   // the same state answered twice: two latencies, one state answered
  b.state(4);        // states 2 and 3 missing
  b.command(6, 4);   // commands 4 and 5 missing
  b.command(7, 99);  // a state never seen
  b.state(5, robot_state_t::FLAG_WATCHDOG, /*rejected=*/2);
  b.status(0);
  b.status(controller_status_t::FAULT_TILT, "trunk tilt");
  b.status(controller_status_t::FAULT_TILT, "walk refused: stand first");  // follows the fault
  b.probe.set_recording(false);
  b.state(6);  // after the window
  b.command(8, 6);

  const ProbeFigures& f = b.probe.figures();
  EXPECT_EQ(f.states, 3);
  EXPECT_EQ(f.commands, 5);
  EXPECT_EQ(f.statuses, 3);
  EXPECT_EQ(f.states_missing, 2);
  EXPECT_EQ(f.commands_missing, 2);
  EXPECT_EQ(f.latency_us.size(), 3u);
  for (const double l : f.latency_us) EXPECT_GE(l, 0);
  EXPECT_EQ(f.states_answered, 2);
  EXPECT_EQ(f.unmatched_commands, 1);
  EXPECT_EQ(f.command_period_us.size(), 4u);
  EXPECT_EQ(f.watchdog_states, 1);
  EXPECT_EQ(f.rejected_commands, 2);
  EXPECT_EQ(f.faults, controller_status_t::FAULT_TILT);
  EXPECT_EQ(f.fault_text, "trunk tilt");
  EXPECT_EQ(f.undecodable, 0);
  EXPECT_GT(f.window_s(), 0);
  EXPECT_EQ(b.probe.mode(), +controller_status_t::MODE_STAND);
}

TEST(StackProbe, NamesFaultBits) {
  EXPECT_EQ(fault_names(0), "none");
  EXPECT_EQ(fault_names(controller_status_t::FAULT_STALE_STATE), "stale state");
  const int32_t tilt_robot_unknown =
      int32_t{controller_status_t::FAULT_TILT} + controller_status_t::FAULT_ROBOT + 64;
  EXPECT_EQ(fault_names(tilt_robot_unknown), "tilt, robot, other");
}

TEST(StackProbe, CountsUndecodableMessages) {
  Bus b;
  b.probe.set_recording(true);
  const uint8_t junk[5] = {1, 2, 3, 4, 5};
  b.bus.publish_raw("ROBOT_STATE", junk, sizeof junk);
  b.bus.publish_raw("ROBOT_COMMAND", junk, sizeof junk);
  b.probe.spin(0);
  EXPECT_EQ(b.probe.figures().undecodable, 2);
  EXPECT_EQ(b.probe.figures().states, 0);
}

}  // namespace
}  // namespace evoloco
