// evoloco-log: tools over LCM log files.
//   evoloco-log stats  LOG                   per-channel messages, rate, bytes, seq gaps
//   evoloco-log export LOG --out DIR         one CSV per channel, every field decoded
//   evoloco-log replay LOG [--speed S]       plays the log onto the bus
//   evoloco-log verify LOG                   recomputes ROBOT_COMMAND from ROBOT_STATE
//   evoloco-log view   LOG --out PAGE.html   a self-contained 3D replay page (viewer/)
// Exit status: 0 fine, 1 the log is truncated/corrupt (the valid part was processed) or verify
// found a difference, 2 bad usage or input.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "controller/controller_options.h"

#include "core/archive/archive_file.h"
#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "core/transport/message_codec.h"
#include "logger/csv_export.h"
#include "logger/log_reader.h"
#include "logger/log_summary.h"
#include "logger/pd_hold_producer.h"
#include "logger/replay.h"
#include "logger/verify.h"
#ifdef EVOLOCO_HAVE_VIEWER
#include "viewer/replay_page.h"
#endif

namespace {

using evoloco::Config;
using evoloco::po::value;

constexpr const char* kUsage =
    "usage: evoloco-log COMMAND LOG [options]   (LOG may also be given as --log LOG)\n"
    "commands:\n"
    "  stats   per-channel messages, rate, bytes, seq gaps and the log's duration and run info\n"
    "  export  decode every message of the project's types into OUT/<channel>.csv\n"
    "  replay  play the log onto the LCM bus at a chosen speed and channel filter\n"
    "  verify  feed ROBOT_STATE to a command producer and compare with the logged ROBOT_COMMAND\n"
    "  view    write a self-contained 3D replay page of the log (three.js inlined, no server)\n"
    "Run 'evoloco-log COMMAND --help' for a command's options.\n";

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

void add_log_option(Config& cfg) {
  cfg.options().add_options()("log", value<std::string>(), "the LCM log file");
}

std::string log_path(const Config& cfg) {
  if (!cfg.has("log")) throw evoloco::ConfigError(cfg.program() + ": no LOG given (see --help)");
  return cfg.get<std::string>("log");
}

void add_filter_options(Config& cfg) {
  cfg.options().add_options()("channels", value<std::string>()->default_value(".*"),
                              "regex of the channels to take (full match)")(
      "exclude", value<std::string>()->default_value(""), "regex of channels to leave out");
}

evoloco::ChannelFilter filter(const Config& cfg) {
  return evoloco::ChannelFilter(cfg.get<std::string>("channels"), cfg.get<std::string>("exclude"));
}

int cmd_stats(int argc, const char* const* argv) {
  Config cfg("evoloco-log stats",
             "summarises an LCM log, or the files of a rotated set together (evoloco-log stats "
             "A-000.lcmlog A-001.lcmlog ...): per channel messages, rate, bytes, seq gaps "
             "(messages lost on the bus); duration; run info");
  cfg.options().add_options()("log", value<std::vector<std::string>>()->composing(),
                              "the LCM log file(s)");
  if (!cfg.parse(argc, argv)) return 0;
  if (!cfg.has("log")) throw evoloco::ConfigError("evoloco-log stats: no LOG given (see --help)");
  const auto names = cfg.get<std::vector<std::string>>("log");
  const auto s = evoloco::summarize_logs({names.begin(), names.end()});
  s.print(stdout);
  return s.error ? 1 : 0;
}

int cmd_export(int argc, const char* const* argv) {
  Config cfg("evoloco-log export",
             "writes OUT/<channel>.csv per channel with every field of the project's types "
             "(arrays as q[0].., archive cells in <channel>.cells.csv); foreign types are listed "
             "and skipped");
  add_log_option(cfg);
  cfg.options().add_options()("out", value<std::string>(), "output directory");
  add_filter_options(cfg);
  if (!cfg.parse(argc, argv)) return 0;
  if (!cfg.has("out")) throw evoloco::ConfigError("evoloco-log export: --out DIR is required");
  const auto r = evoloco::export_csv(log_path(cfg), {cfg.get<std::string>("out"), filter(cfg)});
  for (const auto& [file, rows] : r.files) {
    std::printf("wrote %s (%lld rows)\n", file.c_str(), static_cast<long long>(rows));
  }
  for (const auto& [channel, n] : r.unknown_channels) {
    std::printf("skipped %s: %lld messages of a type that is not the project's\n", channel.c_str(),
                static_cast<long long>(n));
  }
  for (const auto& w : r.warnings)
    std::fprintf(stderr, "evoloco-log export: warning: %s\n", w.c_str());
  if (r.error) {
    std::fprintf(stderr, "evoloco-log export: error: %s (exported the events before it)\n",
                 r.error->c_str());
    return 1;
  }
  return r.undecodable.empty() ? 0 : 1;
}

int cmd_replay(int argc, const char* const* argv) {
  Config cfg("evoloco-log replay", "plays an LCM log onto the bus");
  add_log_option(cfg);
  cfg.options().add_options()(
      "speed", value<double>()->default_value(1.0),
      "playback speed: 1 real time, 2 twice as fast, 0 as fast as possible");
  add_filter_options(cfg);
  evoloco::add_bus_options(cfg.options());
  if (!cfg.parse(argc, argv)) return 0;
  const double speed = cfg.get_in_range<double>("speed", 0, 1e6);
  evoloco::LcmBus bus(evoloco::bus_options(cfg));
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  const auto r = evoloco::replay_log(log_path(cfg), bus, {speed, filter(cfg)}, &g_stop);
  std::printf("published %lld events on %s (%lld filtered out)\n",
              static_cast<long long>(r.published), bus.url().c_str(),
              static_cast<long long>(r.skipped));
  if (r.error) {
    std::fprintf(stderr, "evoloco-log replay: error: %s (played the events before it)\n",
                 r.error->c_str());
    return 1;
  }
  return 0;
}

int cmd_verify(int argc, const char* const* argv) {
  Config cfg("evoloco-log verify",
             "feeds the logged ROBOT_STATE stream to a command producer and compares what it "
             "computes with the logged ROBOT_COMMAND (paired by state_seq), reporting the first "
             "difference. Producers: controller (the controller library, configured by "
             "--controller_config and fed the logged POLICY_SELECT and EVOLOCO_ARCHIVE events; "
             "a lockstep run is reproduced exactly), pd_hold (joint PD to the robot's nominal "
             "stance, logger/pd_hold_producer.h).");
  add_log_option(cfg);
  cfg.options().add_options()  //
      ("producer", value<std::string>()->default_value("pd_hold"),
       "command producer: controller or pd_hold")  //
      ("controller_config", value<std::string>()->default_value("config/controller.ini"),
       "controller producer: the controller's config file as used in the run")  //
      ("archive", value<std::string>()->default_value(""),
       "controller producer: archive file loaded at start (as --archive of the run); "
       "EVOLOCO_ARCHIVE events in the log are applied too")  //
      ("robot", value<std::string>()->default_value("config/robots/anymal.ini"),
       "robot description (pd_hold holds its nominal stance)")                              //
      ("kp", value<double>()->default_value(80.0), "pd_hold stiffness, N m/rad")            //
      ("kd", value<double>()->default_value(2.0), "pd_hold damping, N m s/rad")             //
      ("tolerance", value<double>()->default_value(0.0), "absolute; 0: bit-exact")          //
      ("compare_seq", value<bool>()->default_value(false), "also compare command seq")      //
      ("compare_utime", value<bool>()->default_value(false), "also compare command utime")  //
      ("state_channel", value<std::string>()->default_value("ROBOT_STATE"), "")             //
      ("command_channel", value<std::string>()->default_value("ROBOT_COMMAND"), "");
  if (!cfg.parse(argc, argv)) return 0;
  const auto producer_name = cfg.get<std::string>("producer");
  evoloco::CommandProducer producer;
  std::unique_ptr<evoloco::RobotModel> robot;
  std::unique_ptr<evoloco::Controller> controller;
  evoloco::PdHoldParams params;
  std::shared_ptr<std::map<int64_t, int>> answers;  // state seq -> logged commands answering it
  if (producer_name == "controller") {
    // The controller exactly as the process builds it from its config file.
    const auto file = evoloco::resolve_project_path(cfg.get_path("controller_config"));
    std::ifstream in(file);
    if (!in) cfg.fail("controller_config", "cannot be read");
    const std::string text{std::istreambuf_iterator<char>(in), {}};
    evoloco::Config ccfg("evoloco-log verify", "controller configuration");
    evoloco::add_controller_options(ccfg.options());
    ccfg.options().add_options()("robot.file",
                                 value<std::string>()->default_value("config/robots/anymal.ini"),
                                 "")("control.auto_stand", value<bool>()->default_value(false), "");
    ccfg.parse_ini_text(text, file.string());
    std::filesystem::path robot_file = ccfg.get<std::string>("robot.file");
    if (robot_file.is_relative()) {
      const auto beside = file.parent_path() / robot_file;
      robot_file =
          std::filesystem::exists(beside) ? beside : evoloco::resolve_project_path(robot_file);
    }
    robot = std::make_unique<evoloco::RobotModel>(evoloco::RobotModel::load(robot_file));
    controller = std::make_unique<evoloco::Controller>(
        *robot, evoloco::controller_params(ccfg, *robot, robot_file.string()));
    if (const auto a = cfg.get<std::string>("archive"); !a.empty()) {
      controller->set_archive(evoloco::load_archive(cfg.get_path("archive")));
    }
    if (ccfg.get<bool>("control.auto_stand")) {
      evoloco::policy_select_t stand{};
      stand.command = evoloco::policy_select_t::COMMAND_STAND;
      controller->request(stand);
    }
    // A lockstep robot re-sends a state nobody answered yet (e.g. before the controller was
    // up), and a controller that saw both copies answered both. The controller ticked once per
    // logged command, so each state copy is fed while commands answering its seq remain.
    answers = std::make_shared<std::map<int64_t, int>>();
    {
      evoloco::LogReader reader(log_path(cfg));
      const std::string command_channel = cfg.get<std::string>("command_channel");
      while (const auto e = reader.next()) {
        if (e->channel != command_channel) continue;
        evoloco::joint_command_t c;
        if (evoloco::decode_message(e->data.data(), e->data.size(), c) ==
            evoloco::DecodeStatus::kOk) {
          ++(*answers)[c.state_seq];
        }
      }
    }
    producer.command_for =
        [&](const evoloco::robot_state_t& s) -> std::optional<evoloco::joint_command_t> {
      const auto it = answers->find(s.seq);
      if (it == answers->end() || it->second == 0) return std::nullopt;
      --it->second;
      return controller->tick(s);
    };
    producer.observe = [&](const evoloco::LogEventView& e) {
      if (e.channel == "POLICY_SELECT") {
        evoloco::policy_select_t m;
        if (evoloco::decode_message(e.data.data(), e.data.size(), m) == evoloco::DecodeStatus::kOk)
          controller->request(m);
      } else if (e.channel == "EVOLOCO_ARCHIVE") {
        try {
          const auto a = evoloco::decode_archive(e.data.data(), e.data.size(), "logged archive");
          if (!controller->archive() || controller->archive()->archive_id != a.archive_id) {
            controller->set_archive(a);
          }
        } catch (const std::exception&) {
          // The process ignored it too (it reports and carries on).
        }
      }
    };
  } else if (producer_name == "pd_hold") {
    robot = std::make_unique<evoloco::RobotModel>(
        evoloco::RobotModel::load(evoloco::resolve_project_path(cfg.get_path("robot"))));
    const auto& nominal = robot->nominal_q();
    params = {std::vector<double>(nominal.data(), nominal.data() + nominal.size()),
              cfg.get<double>("kp"), cfg.get<double>("kd")};
    producer.command_for =
        [&](const evoloco::robot_state_t& s) -> std::optional<evoloco::joint_command_t> {
      return evoloco::pd_hold_command(s, params);
    };
  } else {
    cfg.fail("producer", "is not a known producer (known: controller, pd_hold)");
  }
  evoloco::VerifyOptions options;
  options.state_channel = cfg.get<std::string>("state_channel");
  options.command_channel = cfg.get<std::string>("command_channel");
  options.tolerance = cfg.get_in_range<double>("tolerance", 0, 1e300);
  options.compare_seq = cfg.get<bool>("compare_seq");
  options.compare_utime = cfg.get<bool>("compare_utime");
  const auto r = evoloco::verify_commands(log_path(cfg), producer, options);
  std::printf("%s\n%s\n", r.summary().c_str(), r.ok() ? "verify: OK" : "verify: FAILED");
  return r.ok() ? 0 : 1;
}

int cmd_view(int argc, const char* const* argv) {
#ifdef EVOLOCO_HAVE_VIEWER
  Config cfg("evoloco-log view",
             "writes one self-contained HTML page that replays the log in 3D: the robot from "
             "its URDF, the SRBD reference as a ghost, footholds and swing targets, contact "
             "forces, the path, the controller's mode, cell and faults, and the archive map. "
             "three.js is inlined; the page opens from the file with no server. Robot states "
             "are downsampled to --rate_hz frames per second of log time (docs/viewer.md).");
  add_log_option(cfg);
  cfg.options().add_options()                                                             //
      ("out", value<std::string>(), "the page to write, e.g. replay.html")                //
      ("rate_hz", value<double>()->default_value(30.0), "frames per second of log time")  //
      ("robot", value<std::string>()->default_value("config/robots/anymal.ini"),
       "robot description (URDF, trunk, feet)")  //
      ("archive", value<std::string>()->default_value(""),
       "archive file for the archive map; empty: the log's newest EVOLOCO_ARCHIVE, if any")  //
      ("title", value<std::string>()->default_value(""), "page title");
  if (!cfg.parse(argc, argv)) return 0;
  if (!cfg.has("out")) throw evoloco::ConfigError("evoloco-log view: --out PAGE.html is required");
  evoloco::ReplayPageOptions options;
  options.rate_hz = cfg.get_in_range<double>("rate_hz", 0.1, 1000);
  if (!cfg.get<std::string>("archive").empty()) options.archive_file = cfg.get_path("archive");
  options.title = cfg.get<std::string>("title");
  const auto robot =
      evoloco::RobotModel::load(evoloco::resolve_project_path(cfg.get_path("robot")));
  const std::string out = cfg.get<std::string>("out");
  const auto s = evoloco::write_replay_page(log_path(cfg), robot, out, options);
  std::printf(
      "wrote %s: %lld frames at %g per s from %lld robot states, %.3f..%.3f s; %lld SRBD "
      "references, %lld controller statuses; archive map: %s\n",
      out.c_str(), s.frames, options.rate_hz, s.states, s.first_time_s, s.last_time_s, s.references,
      s.statuses,
      s.archive_source.empty()
          ? "none"
          : (std::to_string(s.archive_cells) + " cells (" + s.archive_source + ")").c_str());
  if (s.undecodable > 0) {
    std::fprintf(stderr,
                 "evoloco-log view: warning: %lld messages did not decode and were skipped\n",
                 s.undecodable);
  }
  if (s.log_error) {
    std::fprintf(stderr, "evoloco-log view: error: %s (the page holds the events before it)\n",
                 s.log_error->c_str());
    return 1;
  }
  return 0;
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
    // argv for the subcommand: "evoloco-log COMMAND" then its options; bare arguments before
    // the first option are log files (one; several for stats).
    std::vector<std::string> args{"evoloco-log " + command};
    bool leading = true;
    for (int i = 2; i < argc; ++i) {
      leading = leading && argv[i][0] != '-';
      if (leading) args.push_back("--log");
      args.push_back(argv[i]);
    }
    std::vector<const char*> sub;
    for (const auto& a : args) sub.push_back(a.c_str());
    const int n = static_cast<int>(sub.size());
    if (command == "stats") return cmd_stats(n, sub.data());
    if (command == "export") return cmd_export(n, sub.data());
    if (command == "replay") return cmd_replay(n, sub.data());
    if (command == "verify") return cmd_verify(n, sub.data());
    if (command == "view") return cmd_view(n, sub.data());
    std::fprintf(stderr, "evoloco-log: unknown command '%s'\n%s", command.c_str(), kUsage);
    return 2;
  });
}
