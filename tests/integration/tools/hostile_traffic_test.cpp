// The real simulator and controller stand the robot in real time while evoloco-spray sprays
// their channels with hostile traffic for 10 s at 2 kHz (random, truncated, bad-length, NaN,
// replayed, reordered, bit-flipped and forged messages). Both processes keep running, the robot
// keeps standing with no fall flag, and every hostile message is counted by the process it was
// aimed at. With a key every kind is refused; without one the malformed kinds are.
#include <gtest/gtest.h>
#include <evoloco/controller_status_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/security/message_auth.h"
#include "core/transport/lcm_bus.h"
#include "tests/support/subprocess.h"

namespace evoloco {
namespace {

using namespace std::chrono_literals;
using testing::Subprocess;

const std::string kUrl = "udpm://239.255.76.67:7667?ttl=0";

// UDP datagrams the kernel dropped for full socket buffers in this network namespace
// (/proc/net/snmp, Udp RcvbufErrors): a hostile message lost there reached no process.
int64_t udp_receive_buffer_drops() {
  std::ifstream in("/proc/net/snmp");
  std::string header, values;
  while (std::getline(in, header)) {
    if (header.rfind("Udp:", 0) != 0 || !std::getline(in, values)) continue;
    std::istringstream h(header), v(values);
    std::string name, value;
    while (h >> name && v >> value) {
      if (name == "RcvbufErrors") return std::stoll(value);
    }
  }
  return 0;
}

// "ROBOT_COMMAND truncated 2, bad_mac 5; SIM_CONTROL ..." -> per channel sums.
std::map<std::string, int64_t> per_channel(const std::string& drop_text) {
  std::map<std::string, int64_t> out;
  std::stringstream in(drop_text);
  for (std::string part; std::getline(in, part, ';');) {
    std::istringstream words(part);
    std::string channel;
    words >> channel;
    int64_t sum = 0;
    for (std::string w; words >> w;) {
      if (!w.empty() && w.back() == ',') w.pop_back();
      if (!w.empty() && std::all_of(w.begin(), w.end(), ::isdigit)) sum += std::stoll(w);
    }
    if (!channel.empty()) out[channel] += sum;
  }
  return out;
}

struct Sprayed {
  std::map<std::string, int64_t> sent;
  std::string output;
};

Sprayed parse_spray(const std::string& text) {
  Sprayed s;
  s.output = text;
  const std::regex line("sent (\\w+) (\\d+)");
  for (std::sregex_iterator it(text.begin(), text.end(), line), end; it != end; ++it) {
    s.sent[(*it)[1]] = std::stoll((*it)[2]);
  }
  return s;
}

class HostileTraffic : public ::testing::Test {
 protected:
  void start(bool keyed) {
    ASSERT_TRUE(testing::udpm_available());
    std::vector<std::string> key;
    if (keyed) {
      write_new_key_file(dir_.path() / "robot.key");
      key = {"--security.key_file", (dir_.path() / "robot.key").string()};
    }
    bus_ = std::make_unique<LcmBus>(
        BusOptions{.url = kUrl, .key_file = keyed ? key[1] : std::string()});
    state_sub_ = bus_->subscribe<robot_state_t>(
        "ROBOT_STATE", [this](const robot_state_t& s, int64_t) { state_ = s, ++states_; });
    status_sub_ = bus_->subscribe<controller_status_t>(
        "CONTROLLER_STATUS", [this](const controller_status_t& s, int64_t) { status_ = s; });
    std::vector<std::string> sim = {testing::bin_path("evoloco-simulator").string(), "--config",
                                    testing::source_path("config/simulator.ini").string(),
                                    "--lcm.url", kUrl};
    std::vector<std::string> ctrl = {testing::bin_path("evoloco-controller").string(),
                                     "--config",
                                     testing::source_path("config/controller.ini").string(),
                                     "--lcm.url",
                                     kUrl,
                                     "--control.stand_up_s",
                                     "1.0",
                                     "--control.auto_stand",
                                     "true"};
    // As on a robot: the real-time processes run SCHED_FIFO (when permitted), so a busy
    // machine (CI, other tests) does not starve them and what is tested is the hostile traffic.
    // A stall of this VM (tens of ms, seen at load 20 even under SCHED_FIFO) must not be
    // mistaken for the traffic's doing: the detection times are the fault tests' business.
    sim.insert(sim.end(), {"--realtime.fifo_priority", "80", "--safety.watchdog_ms", "500"});
    ctrl.insert(ctrl.end(), {"--realtime.fifo_priority", "70", "--realtime.lock_memory", "true",
                             "--control.state_timeout_ms", "500"});
    sim.insert(sim.end(), key.begin(), key.end());
    ctrl.insert(ctrl.end(), key.begin(), key.end());
    sim_ = std::make_unique<Subprocess>(sim, dir_.path() / "sim.log");
    ctrl_ = std::make_unique<Subprocess>(ctrl, dir_.path() / "ctrl.log");
    // The logger records everything, hostile or not, and counts what does not decode.
    logger_ = std::make_unique<Subprocess>(
        std::vector<std::string>{testing::bin_path("evoloco-logger").string(), "--config",
                                 testing::source_path("config/logger.ini").string(), "--lcm.url",
                                 kUrl, "--out", (dir_.path() / "logs").string()},
        dir_.path() / "logger.log");
  }
  bool wait_for(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
    return testing::eventually(
        [&] {
          while (bus_->handle_timeout_ms(0) > 0) {
          }
          bus_->handle_timeout_ms(2);
          return pred();
        },
        timeout);
  }
  // Runs evoloco-spray to its end while this test keeps reading the robot's state.
  Sprayed spray(const std::string& kinds) {
    const auto out = dir_.path() / "spray.out";
    Subprocess p({testing::bin_path("evoloco-spray").string(), "--lcm.url", kUrl, "--rate", "2000",
                  "--duration-s", "10", "--seed", "7", "--kinds", kinds},
                 out);
    lowest_height_ = 1e9;
    std::optional<int> rc;
    const auto end = std::chrono::steady_clock::now() + 120s;
    while (!(rc = p.wait_for(0ms)) && std::chrono::steady_clock::now() < end) {
      while (bus_->handle_timeout_ms(0) > 0) {
      }
      bus_->handle_timeout_ms(5);
      if (states_ > 0) lowest_height_ = std::min(lowest_height_, state_.base_pos_world[2]);
      fell_ = fell_ || (state_.flags & robot_state_t::FLAG_FALLEN);
    }
    EXPECT_EQ(rc.value_or(-1), 0) << testing::read_text(out);
    // Counts from after the last hostile message: a status published 200 ms later (status is
    // 10 Hz), and the robot's state of then.
    const int64_t done_us = wall_utime();
    EXPECT_TRUE(wait_for([&] { return status_.utime > done_us + 200'000; }, 10s));
    return parse_spray(testing::read_text(out));
  }
  std::string logs() const {
    return "simulator:\n" + testing::read_text(dir_.path() / "sim.log") + "\ncontroller:\n" +
           testing::read_text(dir_.path() / "ctrl.log");
  }
  // Stops both; their exit lines name what they dropped.
  void stop_all() {
    EXPECT_TRUE(sim_->running()) << logs();
    EXPECT_TRUE(ctrl_->running()) << logs();
    EXPECT_TRUE(logger_->running()) << testing::read_text(dir_.path() / "logger.log");
    EXPECT_EQ(ctrl_->stop(), 0);
    EXPECT_EQ(sim_->stop(), 0);
    EXPECT_EQ(logger_->stop(), 0);
    // The logger's statistics count the hostile payloads on the channels it recorded, and the
    // log it wrote reads back whole.
    const std::string stats = testing::read_text(dir_.path() / "logger.log");
    EXPECT_NE(stats.find("ROBOT_COMMAND undecodable:"), std::string::npos) << stats;
    std::vector<std::filesystem::path> files;
    for (const auto& e : std::filesystem::recursive_directory_iterator(dir_.path() / "logs")) {
      if (e.is_regular_file()) files.push_back(e.path());
    }
    ASSERT_FALSE(files.empty());
    Subprocess reader({testing::bin_path("evoloco-log").string(), "stats", files.front().string()},
                      dir_.path() / "log-stats.txt");
    EXPECT_EQ(reader.wait_for(60s).value_or(-1), 0)
        << testing::read_text(dir_.path() / "log-stats.txt");
    EXPECT_NE(testing::read_text(dir_.path() / "log-stats.txt").find("undecodable"),
              std::string::npos);
  }
  // Sums of the simulator's exit line "messages dropped before the simulator saw them: ...".
  std::map<std::string, int64_t> simulator_drops() const {
    const std::string log = testing::read_text(dir_.path() / "sim.log");
    const std::string key = "messages dropped before the simulator saw them: ";
    const size_t at = log.rfind(key);
    if (at == std::string::npos) return {};
    return per_channel(log.substr(at + key.size(), log.find('\n', at) - at - key.size()));
  }

  testing::ScratchDir dir_{"hostile"};
  std::unique_ptr<LcmBus> bus_;
  LcmBus::Subscription state_sub_, status_sub_;
  robot_state_t state_{};
  controller_status_t status_{};
  int64_t states_ = 0;
  double lowest_height_ = 1e9;
  bool fell_ = false;
  std::unique_ptr<Subprocess> sim_, ctrl_, logger_;
};

TEST_F(HostileTraffic, KeyedStackRefusesAndCountsEveryKind) {
  start(/*keyed=*/true);
  ASSERT_TRUE(wait_for([&] { return status_.mode == controller_status_t::MODE_STAND; }, 30s))
      << logs();
  wait_for([&] { return false; }, 1s);  // settle in the stance (keeps reading the bus)
  const int64_t ticks_before = status_.ticks;
  const int64_t kernel_drops_before = udp_receive_buffer_drops();
  const Sprayed s = spray("random,truncated,bad_length,nan,replayed,reordered,bit_flipped,forged");
  const int64_t kernel_drops = udp_receive_buffer_drops() - kernel_drops_before;
  std::printf("%s", s.output.c_str());
  std::printf(
      "robot lowest trunk height %.3f m; controller ticks during the spray %lld; kernel "
      "receive-buffer drops %lld\ncontroller: %s\n",
      lowest_height_, static_cast<long long>(status_.ticks - ticks_before),
      static_cast<long long>(kernel_drops), status_.drop_text.c_str());

  EXPECT_FALSE(fell_) << logs();
  EXPECT_GT(lowest_height_, 0.40) << logs();
  EXPECT_EQ(status_.mode, +controller_status_t::MODE_STAND) << status_.fault_text;
  EXPECT_EQ(status_.faults, 0) << status_.fault_text;
  // The controller kept ticking through it (its rate is a benchmark figure, not asserted).
  EXPECT_GT(status_.ticks, ticks_before + 1000);
  // Every hostile message aimed at the robot or the controller was refused and counted there.
  const auto controller = per_channel(status_.drop_text);
  const int64_t sent_states = s.sent.at("ROBOT_STATE"), sent_selects = s.sent.at("POLICY_SELECT");
  EXPECT_GT(sent_states, 2000);
  const int64_t counted_states = controller.count("ROBOT_STATE") ? controller.at("ROBOT_STATE") : 0;
  EXPECT_LE(counted_states, sent_states + sent_states / 100);  // + real states reordered
  EXPECT_GE(counted_states + kernel_drops, sent_states) << status_.drop_text;
  const int64_t counted_selects =
      controller.count("POLICY_SELECT") ? controller.at("POLICY_SELECT") : 0;
  EXPECT_LE(counted_selects, sent_selects);
  EXPECT_GE(counted_selects + kernel_drops, sent_selects) << status_.drop_text;
  const int64_t robot_counted = state_.rejected_undecodable + state_.rejected_unauthenticated +
                                state_.rejected_bad_mac + state_.rejected_replayed;
  const int64_t sent_commands = s.sent.at("ROBOT_COMMAND");
  EXPECT_LE(robot_counted, sent_commands);
  EXPECT_GE(robot_counted + kernel_drops, sent_commands)
      << "undecodable " << state_.rejected_undecodable << " unauthenticated "
      << state_.rejected_unauthenticated << " bad_mac " << state_.rejected_bad_mac << " replayed "
      << state_.rejected_replayed;
  EXPECT_GT(state_.rejected_unauthenticated, 0);  // the forged take-over commands
  EXPECT_GT(state_.rejected_bad_mac, 0);          // tampered and bit-flipped
  EXPECT_GT(state_.rejected_replayed, 0);         // replayed and reordered
  // The controller's own commands all went through: no validation rejections on the robot.
  EXPECT_EQ(state_.rejected_out_of_order, 0);
  stop_all();
  const auto sim = simulator_drops();
  EXPECT_GE((sim.count("SIM_CONTROL") ? sim.at("SIM_CONTROL") : 0) + kernel_drops,
            s.sent.at("SIM_CONTROL"))
      << logs();
}

TEST_F(HostileTraffic, UnkeyedStackSurvivesAndCountsMalformedMessages) {
  start(/*keyed=*/false);
  ASSERT_TRUE(wait_for([&] { return status_.mode == controller_status_t::MODE_STAND; }, 30s))
      << logs();
  const int64_t kernel_drops_before = udp_receive_buffer_drops();
  // Without a key, replays and forgeries look like the real thing (that is what the key is
  // for); the malformed kinds must still be dropped and counted. NaN commands and states are
  // valid messages refused by the robot's and the controller's own rules.
  const Sprayed s = spray("random,truncated,bad_length,nan");
  const int64_t kernel_drops = udp_receive_buffer_drops() - kernel_drops_before;
  std::printf("%s", s.output.c_str());
  std::printf("lowest trunk height %.3f m; controller: %s\n", lowest_height_,
              status_.drop_text.c_str());
  EXPECT_FALSE(fell_) << logs();
  EXPECT_GT(lowest_height_, 0.40) << logs();
  EXPECT_EQ(status_.mode, +controller_status_t::MODE_STAND) << status_.fault_text;
  const int64_t robot_counted = state_.rejected_undecodable + state_.rejected_nonfinite;
  EXPECT_LE(robot_counted, s.sent.at("ROBOT_COMMAND"));
  EXPECT_GE(robot_counted + kernel_drops, s.sent.at("ROBOT_COMMAND"))
      << "undecodable " << state_.rejected_undecodable << " nonfinite "
      << state_.rejected_nonfinite;
  const auto controller = per_channel(status_.drop_text);
  EXPECT_GE((controller.count("ROBOT_STATE") ? controller.at("ROBOT_STATE") : 0) + kernel_drops,
            s.sent.at("ROBOT_STATE"))
      << status_.drop_text;
  stop_all();
  const auto sim = simulator_drops();
  EXPECT_GE((sim.count("SIM_CONTROL") ? sim.at("SIM_CONTROL") : 0) + kernel_drops,
            s.sent.at("SIM_CONTROL"))
      << logs();
}

}  // namespace
}  // namespace evoloco
