// evoloco-log: tools over LCM log files.
//   evoloco-log stats  LOG                   per-channel messages, rate, bytes, seq gaps
//   evoloco-log export LOG --out DIR         one CSV per channel, every field decoded
//   evoloco-log replay LOG [--speed S]       plays the log onto the bus
//   evoloco-log verify LOG                   recomputes ROBOT_COMMAND from ROBOT_STATE
//   evoloco-log view   LOG --out PAGE.html   a self-contained 3D replay page (viewer/)
// Exit status: 0 fine, 1 the log is truncated/corrupt (the valid part was processed) or verify
// found a difference, 2 bad usage or input. The commands are library functions
// (logger/log_commands.h; the controller producer: controller/log_producer/; view: viewer/).
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "controller/log_producer/controller_log_producer.h"
#include "core/config/config.h"
#include "logger/log_commands.h"
#ifdef EVOLOCO_HAVE_VIEWER
#include "viewer/replay_command.h"
#endif

namespace {

constexpr const char* kUsage =
    "usage: evoloco-log COMMAND LOG [options]   (LOG may also be given as --log LOG)\n"
    "commands:\n"
    "  stats   per-channel messages, rate, bytes, seq gaps and the log's duration and run info\n"
    "  export  decode every message of the project's types into OUT/<channel>.csv\n"
    "  replay  play the log onto the LCM bus at a chosen speed and channel filter\n"
    "  verify  feed ROBOT_STATE to a command producer and compare with the logged ROBOT_COMMAND\n"
    "  view    write a self-contained 3D replay page of the log (three.js inlined, no server)\n"
    "Run 'evoloco-log COMMAND --help' for a command's options.\n";

int view(int argc, const char* const* argv) {
#ifdef EVOLOCO_HAVE_VIEWER
  return evoloco::log_view_command(argc, argv);
#else
  (void)argc;
  (void)argv;
  std::fprintf(stderr,
               "evoloco-log view: not built: three.js was missing at configure time (run "
               "scripts/setup, then configure again)\n");
  return 2;
#endif
}

}  // namespace

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-log", [&] {
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
      std::fputs(kUsage, argc < 2 ? stderr : stdout);
      return argc < 2 ? 2 : 0;
    }
    const std::string command = argv[1];
    const std::vector<std::string> args = evoloco::log_subcommand_args(argc, argv);
    std::vector<const char*> sub;
    for (const auto& a : args) sub.push_back(a.c_str());
    const int n = static_cast<int>(sub.size());
    if (command == "stats") return evoloco::log_stats_command(n, sub.data());
    if (command == "export") return evoloco::log_export_command(n, sub.data());
    if (command == "replay") return evoloco::log_replay_command(n, sub.data());
    if (command == "verify") {
      return evoloco::log_verify_command(n, sub.data(), {evoloco::controller_verify_producer()});
    }
    if (command == "view") return view(n, sub.data());
    std::fprintf(stderr, "evoloco-log: unknown command '%s'\n%s", command.c_str(), kUsage);
    return 2;
  });
}
