// MessageAuthenticator and ReplayGuard: signed messages verify; forged, tampered, unsigned and
// replayed ones are refused by kind; key files are checked. And LcmBus over memq:// with keys.
#include "core/security/message_auth.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>

#include "core/transport/lcm_bus.h"
#include "tests/unit/logger/sample_messages.h"

namespace evoloco {
namespace {

namespace fs = std::filesystem;
using testing::encode;

std::array<uint8_t, kKeyBytes> key_of(uint8_t fill) {
  std::array<uint8_t, kKeyBytes> k{};
  k.fill(fill);
  return k;
}

constexpr int64_t kNow = 1'800'000'000'000'000;  // us
constexpr int64_t kWindow = 1'000'000;

// A sample command with a zero trailer, as a sender without a key sends it.
std::vector<uint8_t> plain_command() {
  joint_command_t c = testing::make_sample_messages(4).joint_command;
  c.auth = auth_t{};
  return encode(c);
}

std::vector<uint8_t> signed_command(MessageAuthenticator& a, int64_t utime = kNow) {
  auto b = plain_command();
  a.sign("ROBOT_COMMAND", b.data(), b.size(), utime);
  return b;
}

TEST(MessageAuth, SignedVerifiesAndCarriesItsTrailer) {
  MessageAuthenticator sender(key_of(7));
  const MessageAuthenticator receiver(key_of(7));
  const auto b = signed_command(sender);
  AuthTrailer t;
  ASSERT_EQ(receiver.check("ROBOT_COMMAND", b.data(), b.size(), t), AuthVerdict::kAuthentic);
  EXPECT_EQ(t.session, sender.session());
  EXPECT_EQ(t.counter, 1);
  EXPECT_EQ(t.utime_us, kNow);
  joint_command_t decoded;  // the signed bytes are still a valid message
  EXPECT_EQ(decode_message(b.data(), b.size(), decoded), DecodeStatus::kOk);
  EXPECT_EQ(decoded.auth.session, sender.session());
}

TEST(MessageAuth, TamperedForgedUnsignedAndOtherChannelAreRefused) {
  MessageAuthenticator sender(key_of(7));
  const MessageAuthenticator receiver(key_of(7));
  const auto good = signed_command(sender);
  AuthTrailer t;
  for (size_t i = 0; i < good.size(); ++i) {  // every single byte tampered
    auto b = good;
    b[i] ^= 0x20;
    ASSERT_EQ(receiver.check("ROBOT_COMMAND", b.data(), b.size(), t), AuthVerdict::kBadMac)
        << "byte " << i;
  }
  MessageAuthenticator forger(key_of(8));  // another key
  const auto forged = signed_command(forger);
  EXPECT_EQ(receiver.check("ROBOT_COMMAND", forged.data(), forged.size(), t), AuthVerdict::kBadMac);
  EXPECT_EQ(receiver.check("SIM_CONTROL", good.data(), good.size(), t), AuthVerdict::kBadMac);
  const auto unsigned_bytes = plain_command();
  EXPECT_EQ(receiver.check("ROBOT_COMMAND", unsigned_bytes.data(), unsigned_bytes.size(), t),
            AuthVerdict::kUnauthenticated);
}

TEST(MessageAuth, ReplaysAndStaleMessagesAreRefused) {
  MessageAuthenticator sender(key_of(1));
  const MessageAuthenticator receiver(key_of(1));
  ReplayGuard guard(kWindow);
  const auto first = signed_command(sender);
  const auto second = signed_command(sender);
  AuthTrailer t1, t2;
  ASSERT_EQ(receiver.check("ROBOT_COMMAND", first.data(), first.size(), t1),
            AuthVerdict::kAuthentic);
  ASSERT_EQ(receiver.check("ROBOT_COMMAND", second.data(), second.size(), t2),
            AuthVerdict::kAuthentic);
  EXPECT_EQ(guard.accept(t2, kNow), AuthVerdict::kAuthentic);
  EXPECT_EQ(guard.accept(t1, kNow), AuthVerdict::kReplayed);  // older counter
  EXPECT_EQ(guard.accept(t2, kNow), AuthVerdict::kReplayed);  // the same again
  EXPECT_NE(guard.last_refusal().find("not above"), std::string::npos);
  // A message outside the utime window, e.g. recorded yesterday, is refused even when new.
  const auto late = signed_command(sender, kNow - 2 * kWindow);
  AuthTrailer t3;
  ASSERT_EQ(receiver.check("ROBOT_COMMAND", late.data(), late.size(), t3), AuthVerdict::kAuthentic);
  EXPECT_EQ(guard.accept(t3, kNow), AuthVerdict::kReplayed);
  // A restarted sender (new session) is accepted with its counter starting again at 1.
  MessageAuthenticator restarted(key_of(1));
  const auto fresh = signed_command(restarted);
  AuthTrailer t4;
  ASSERT_EQ(receiver.check("ROBOT_COMMAND", fresh.data(), fresh.size(), t4),
            AuthVerdict::kAuthentic);
  EXPECT_EQ(t4.counter, 1);
  EXPECT_EQ(guard.accept(t4, kNow), AuthVerdict::kAuthentic);
}

class KeyFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("evoloco_key_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(KeyFile, NewKeyLoadsAndIsNeverOverwritten) {
  const fs::path p = dir_ / "robot.key";
  write_new_key_file(p);
  struct stat st {};
  ASSERT_EQ(::stat(p.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const auto k = load_key_file(p);
  EXPECT_THROW(write_new_key_file(p), SecurityError);
  EXPECT_EQ(load_key_file(p), k);
}

TEST_F(KeyFile, BadFilesAreNamedWithWhatIsWrong) {
  const fs::path p = dir_ / "k";
  { std::ofstream(p) << std::string(32, 'a'); }
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  try {
    load_key_file(p);
    FAIL() << "a group-readable key was accepted";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("0640"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
  }
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write);
  EXPECT_NO_THROW(load_key_file(p));
  { std::ofstream(p) << std::string(31, 'a'); }
  EXPECT_THROW(load_key_file(p), SecurityError);
  EXPECT_THROW(load_key_file(dir_ / "missing"), SecurityError);
}

// The bus: a keyed subscriber delivers what a keyed publisher sent and drops, by kind, what an
// unkeyed or wrongly keyed one sent; an unkeyed observer (logger, lcm-spy) still reads all.
TEST_F(KeyFile, BusSignsChecksAndCounts) {
  const fs::path key = dir_ / "a.key", other = dir_ / "b.key";
  write_new_key_file(key);
  write_new_key_file(other);
  const std::string url = "memq://";
  BusOptions keyed{.url = url, .key_file = key.string()};
  LcmBus bus(keyed);  // memq:// is per LCM instance: one bus publishes and receives
  int delivered = 0;
  auto sub = bus.subscribe<joint_command_t>("ROBOT_COMMAND",
                                            [&](const joint_command_t&, int64_t) { ++delivered; });
  joint_command_t cmd = testing::make_sample_messages(2).joint_command;
  cmd.auth = auth_t{};
  bus.publish("ROBOT_COMMAND", cmd);
  bus.publish("ROBOT_COMMAND", cmd);
  while (bus.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(delivered, 2);
  // Unsigned bytes, bytes signed with another key, and a replay of a signed message.
  const auto plain = encode(cmd);
  bus.publish_raw("ROBOT_COMMAND", plain.data(), plain.size());
  MessageAuthenticator forger(load_key_file(other));
  auto forged = plain;
  forger.sign("ROBOT_COMMAND", forged.data(), forged.size(), wall_utime());
  bus.publish_raw("ROBOT_COMMAND", forged.data(), forged.size());
  MessageAuthenticator real(load_key_file(key));
  auto once = plain;
  real.sign("ROBOT_COMMAND", once.data(), once.size(), wall_utime());
  bus.publish_raw("ROBOT_COMMAND", once.data(), once.size());
  bus.publish_raw("ROBOT_COMMAND", once.data(), once.size());
  const uint8_t junk[5] = {1, 2, 3, 4, 5};
  bus.publish_raw("ROBOT_COMMAND", junk, sizeof junk);
  while (bus.handle_timeout_ms(0) > 0) {
  }
  EXPECT_EQ(delivered, 3);  // only the first copy of `once`
  const ChannelCounts c = bus.counts("ROBOT_COMMAND");
  EXPECT_EQ(c.unauthenticated, 1);
  EXPECT_EQ(c.bad_mac, 1);
  EXPECT_EQ(c.replayed, 1);
  EXPECT_EQ(c.decode[DecodeStatus::kForeignFingerprint], 1);
  EXPECT_EQ(bus.auth_errors(), 3);
  EXPECT_NE(bus.drop_text().find("ROBOT_COMMAND"), std::string::npos);
}

TEST(LcmBusHandlers, AnExceptionInAHandlerIsRethrownAfterDispatch) {
  LcmBus bus(BusOptions{.url = "memq://"});
  auto sub = bus.subscribe<policy_select_t>("POLICY_SELECT", [](const policy_select_t&, int64_t) {
    throw std::runtime_error("handler failed");
  });
  bus.publish("POLICY_SELECT", testing::make_sample_messages(1).policy_select);
  EXPECT_THROW(bus.handle_timeout_ms(10), std::runtime_error);
  EXPECT_EQ(bus.handle_timeout_ms(0), 0);  // and the bus goes on
}

}  // namespace
}  // namespace evoloco
