#include "logger/verify.h"

#include <gtest/gtest.h>

#include <cmath>

#include "logger/log_writer.h"
#include "logger/pd_hold_producer.h"
#include "logger/run_info.h"
#include "tests/support/subprocess.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;

const PdHoldParams kParams{{0, 0.4, -0.8, 0, 0.4, -0.8, 0, -0.4, 0.8, 0, -0.4, 0.8}, 80, 2};

// A lockstep-shaped log: state k, then the command answering it. edit changes command k.
fs::path write_log(const fs::path& dir, int n,
                   const std::function<void(int, joint_command_t&)>& edit = {}) {
  LogWriterOptions o;
  o.dir = dir;
  o.name = "lockstep";
  const char* argv[] = {"verify_test"};
  LogWriter w(o, make_run_info("verify_test", 1, argv));
  w.write("POLICY_SELECT", testing::encode(testing::make_sample_messages(1).policy_select), 0);
  for (int k = 0; k < n; ++k) {
    const robot_state_t s = testing::make_robot_state(k, 4);
    w.write("ROBOT_STATE", testing::encode(s), 10 * k);
    joint_command_t c = pd_hold_command(s, kParams);
    if (edit) edit(k, c);
    if (c.num_joints >= 0) w.write("ROBOT_COMMAND", testing::encode(c), 10 * k + 5);
  }
  return w.files().front();
}

CommandProducer pd_hold_producer(int* observed = nullptr) {
  return {[](const robot_state_t& s) -> std::optional<joint_command_t> {
            return pd_hold_command(s, kParams);
          },
          [observed](const LogEventView&) {
            if (observed) ++*observed;
          }};
}

TEST(Verify, ReproducesEveryCommandOfADeterministicProducer) {
  testing::ScratchDir dir("verify");
  int observed = 0;
  const auto r = verify_commands(write_log(dir.path(), 100), pd_hold_producer(&observed));
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.states, 100);
  EXPECT_EQ(r.compared, 100);
  EXPECT_EQ(r.matched, 100);
  EXPECT_FALSE(r.first_difference);
  EXPECT_EQ(observed, 2);  // run info and policy select
}

TEST(Verify, ReportsTheFirstDifferenceWithStateSeqFieldAndOffset) {
  testing::ScratchDir dir("verify");
  const fs::path log = write_log(dir.path(), 100, [](int k, joint_command_t& c) {
    if (k == 42) c.tau_ff[7] = std::nextafter(c.tau_ff[7], 1e9);  // one ulp
    if (k == 60) c.mode = joint_command_t::MODE_DAMPING;
  });
  const auto r = verify_commands(log, pd_hold_producer());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.compared, 100);
  EXPECT_EQ(r.matched, 98);
  ASSERT_TRUE(r.first_difference);
  EXPECT_EQ(r.first_difference->state_seq, 42);
  EXPECT_EQ(r.first_difference->field, "tau_ff[7]");
  EXPECT_GT(r.first_difference->log_offset, 0);
  EXPECT_NE(r.summary().find("state seq 42"), std::string::npos) << r.summary();
  // Within a tolerance the one-ulp change passes, the mode change does not.
  VerifyOptions loose;
  loose.tolerance = 1e-9;
  const auto r2 = verify_commands(log, pd_hold_producer(), loose);
  ASSERT_TRUE(r2.first_difference);
  EXPECT_EQ(r2.first_difference->state_seq, 60);
  EXPECT_EQ(r2.first_difference->field, "mode");
}

TEST(Verify, CountsMissingAndUnexpectedCommands) {
  testing::ScratchDir dir("verify");
  const fs::path log = write_log(dir.path(), 20, [](int k, joint_command_t& c) {
    if (k == 5) c.num_joints = -1;   // not logged
    if (k == 9) c.state_seq = 1000;  // answers a state that never came
  });
  const auto r = verify_commands(log, pd_hold_producer());
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.missing, 2);  // states 5 and 9 got no matching command
  EXPECT_EQ(r.unexpected, 1);
  EXPECT_EQ(r.compared, 18);
  EXPECT_EQ(r.matched, 18);
}

// Loopback multicast queues packets per sending CPU, so the logger can receive an answer just
// before its state: such a command is compared when its state arrives.
TEST(Verify, ACommandLoggedJustBeforeItsStateIsStillCompared) {
  testing::ScratchDir dir("verify");
  LogWriterOptions o;
  o.dir = dir.path();
  o.name = "swapped";
  const char* argv[] = {"verify_test"};
  LogWriter w(o, make_run_info("verify_test", 1, argv));
  for (int k = 0; k < 10; ++k) {
    const robot_state_t s = testing::make_robot_state(k, 4);
    joint_command_t c = pd_hold_command(s, kParams);
    if (k == 4) c.tau_ff[0] += 1.0;  // differs: the early command is really compared
    if (k == 3 || k == 4) {
      w.write("ROBOT_COMMAND", testing::encode(c), 10 * k);
      w.write("ROBOT_STATE", testing::encode(s), 10 * k + 5);
    } else {
      w.write("ROBOT_STATE", testing::encode(s), 10 * k);
      w.write("ROBOT_COMMAND", testing::encode(c), 10 * k + 5);
    }
  }
  const fs::path log = w.files().front();
  w.flush();
  const auto r = verify_commands(log, pd_hold_producer());
  EXPECT_EQ(r.compared, 10) << r.summary();
  EXPECT_EQ(r.matched, 9);
  EXPECT_EQ(r.missing, 0);
  EXPECT_EQ(r.unexpected, 0);
  ASSERT_TRUE(r.first_difference);
  EXPECT_EQ(r.first_difference->state_seq, 4);
}

TEST(Verify, ALogWithoutCommandsDoesNotPass) {
  testing::ScratchDir dir("verify");
  const fs::path log = write_log(dir.path(), 5, [](int, joint_command_t& c) { c.num_joints = -1; });
  const auto r = verify_commands(log, pd_hold_producer());
  EXPECT_EQ(r.compared, 0);
  EXPECT_FALSE(r.ok());
}

TEST(Verify, PdHoldIsTheDocumentedLaw) {
  robot_state_t s = testing::make_robot_state(3, 1);
  const joint_command_t c = pd_hold_command(s, kParams);
  EXPECT_EQ(c.state_seq, 3);
  EXPECT_EQ(c.mode, +joint_command_t::MODE_IMPEDANCE);
  ASSERT_EQ(c.tau_ff.size(), 12u);
  EXPECT_DOUBLE_EQ(c.tau_ff[1], 80 * (0.4 - s.q[1]) - 2 * s.qd[1]);
  EXPECT_EQ(c.q_des[2], -0.8);
  EXPECT_EQ(c.kp[0], 0.0);
}

}  // namespace
}  // namespace evoloco
