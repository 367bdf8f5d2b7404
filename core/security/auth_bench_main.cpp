// evoloco-auth-bench: what authentication and the validating decode path cost per message, for
// the 1 kHz messages (joint_command_t, robot_state_t of the shipped robot): encode, encode + sign,
// check MAC + replay window, validating decode, and lcm-gen's decode alone for comparison.
#include <evoloco/joint_command_t.hpp>
#include <evoloco/robot_state_t.hpp>

#include <chrono>
#include <cstdio>
#include <vector>

#include "core/config/config.h"
#include "core/security/message_auth.h"
#include "core/transport/lcm_bus.h"
#include "core/transport/message_codec.h"

namespace {

using Clock = std::chrono::steady_clock;

template <class F>
double ns_per_call(int n, F&& f) {
  for (int i = 0; i < n / 10; ++i) f(i);  // warm up
  const auto t0 = Clock::now();
  for (int i = 0; i < n; ++i) f(i);
  return std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / n;
}

template <class Msg>
void bench(const char* name, const Msg& msg, int n) {
  std::array<uint8_t, evoloco::kKeyBytes> key{};
  key.fill(0x5a);
  evoloco::MessageAuthenticator sender(key);
  const evoloco::MessageAuthenticator receiver(key);
  std::vector<uint8_t> buf(static_cast<size_t>(msg.getEncodedSize()));
  const double encode =
      ns_per_call(n, [&](int) { msg.encode(buf.data(), 0, static_cast<int>(buf.size())); });
  const double sign = ns_per_call(n, [&](int) {
    msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
    sender.sign("ROBOT_COMMAND", buf.data(), buf.size(), evoloco::wall_utime());
  });
  evoloco::ReplayGuard guard(int64_t{1} << 50);  // the messages are signed ahead of the loop
  // Receive: a fresh signed message each time (the counter must rise), so sign outside timing.
  std::vector<std::vector<uint8_t>> signed_msgs(static_cast<size_t>(n + n / 10), buf);
  for (auto& b : signed_msgs)
    sender.sign("ROBOT_COMMAND", b.data(), b.size(), evoloco::wall_utime());
  size_t next = 0;
  int authentic = 0;
  const double check = ns_per_call(n, [&](int) {
    const auto& b = signed_msgs[next++];
    evoloco::AuthTrailer t;
    if (receiver.check("ROBOT_COMMAND", b.data(), b.size(), t) ==
            evoloco::AuthVerdict::kAuthentic &&
        guard.accept(t, evoloco::wall_utime()) == evoloco::AuthVerdict::kAuthentic) {
      ++authentic;
    }
  });
  Msg out;
  const double safe =
      ns_per_call(n, [&](int) { evoloco::decode_message(buf.data(), buf.size(), out); });
  const double raw =
      ns_per_call(n, [&](int) { out.decode(buf.data(), 0, static_cast<int>(buf.size())); });
  std::printf(
      "%-16s %5zu B  encode %6.0f ns  encode+sign %6.0f ns  check MAC+replay %6.0f ns  "
      "validating decode %6.0f ns  (lcm-gen decode alone %6.0f ns)  [%d/%d authentic]\n",
      name, buf.size(), encode, sign, check, safe, raw, authentic, n);
}

}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-auth-bench", [&] {
    namespace po = evoloco::po;
    evoloco::Config cfg("evoloco-auth-bench",
                        "cost per message of signing, checking and the validating decode path");
    cfg.options().add_options()("n", po::value<int>()->default_value(200000),
                                "messages per measurement");
    if (!cfg.parse(argc, argv)) return 0;
    const int n = cfg.get_in_range<int>("n", 100, 100'000'000);
    evoloco::joint_command_t c{};
    c.num_joints = 12;
    for (auto* v : {&c.tau_ff, &c.q_des, &c.qd_des, &c.kp, &c.kd}) v->assign(12, 0.25);
    evoloco::robot_state_t s{};
    s.num_joints = 12;
    s.joint_names.assign(12, "LF_HAA");
    s.q.assign(12, 0.1);
    s.qd.assign(12, 0.1);
    s.tau.assign(12, 0.1);
    s.num_feet = 4;
    s.foot_names.assign(4, "LF_FOOT");
    s.foot_contact.assign(4, 1);
    s.foot_force_world.assign(4, std::vector<double>(3, 70.0));
    s.base_quat_world[0] = 1;
    bench("joint_command_t", c, n);
    bench("robot_state_t", s, n);
    return 0;
  });
}
