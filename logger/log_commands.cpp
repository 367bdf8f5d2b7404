#include "logger/log_commands.h"

#include <signal.h>

#include <atomic>
#include <cstdio>

#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "logger/csv_export.h"
#include "logger/log_summary.h"
#include "logger/pd_hold_producer.h"
#include "logger/replay.h"

namespace evoloco {

namespace {

using po::value;

std::atomic<bool> g_stop{false};
void on_signal(int) {
  g_stop.store(true);
}

void add_filter_options(Config& cfg) {
  cfg.options().add_options()("channels", value<std::string>()->default_value(".*"),
                              "regex of the channels to take (full match)")(
      "exclude", value<std::string>()->default_value(""), "regex of channels to leave out");
}

ChannelFilter filter(const Config& cfg) {
  return ChannelFilter(cfg.get<std::string>("channels"), cfg.get<std::string>("exclude"));
}

// pd_hold: joint PD to the robot's nominal stance (logger/pd_hold_producer.h).
VerifyProducerKind pd_hold_kind() {
  VerifyProducerKind k;
  k.name = "pd_hold";
  k.add_options = [](po::options_description& o) {
    o.add_options()  //
        ("robot", value<std::string>()->default_value("config/robots/anymal.ini"),
         "robot description (pd_hold holds its nominal stance)")                    //
        ("kp", value<double>()->default_value(80.0), "pd_hold stiffness, N m/rad")  //
        ("kd", value<double>()->default_value(2.0), "pd_hold damping, N m s/rad");
  };
  k.make = [](const Config& cfg, const std::filesystem::path&, const VerifyOptions&) {
    const RobotModel robot = RobotModel::load(resolve_project_path(cfg.get_path("robot")));
    const auto& nominal = robot.nominal_q();
    PdHoldParams params{std::vector<double>(nominal.data(), nominal.data() + nominal.size()),
                        cfg.get<double>("kp"), cfg.get<double>("kd")};
    auto p = std::make_shared<CommandProducer>();
    p->command_for = [params](const robot_state_t& s) -> std::optional<joint_command_t> {
      return pd_hold_command(s, params);
    };
    return std::shared_ptr<const CommandProducer>(std::move(p));
  };
  return k;
}

}  // namespace

std::vector<std::string> log_subcommand_args(int argc, const char* const* argv) {
  std::vector<std::string> args{std::string("evoloco-log ") + (argc > 1 ? argv[1] : "")};
  bool leading = true;
  for (int i = 2; i < argc; ++i) {
    leading = leading && argv[i][0] != '-';
    if (leading) args.push_back("--log");
    args.push_back(argv[i]);
  }
  return args;
}

void add_log_option(Config& cfg) {
  cfg.options().add_options()("log", value<std::string>(), "the LCM log file");
}

std::string log_path(const Config& cfg) {
  if (!cfg.has("log")) throw ConfigError(cfg.program() + ": no LOG given (see --help)");
  return cfg.get<std::string>("log");
}

int log_stats_command(int argc, const char* const* argv) {
  Config cfg("evoloco-log stats",
             "summarises an LCM log, or the files of a rotated set together (evoloco-log stats "
             "A-000.lcmlog A-001.lcmlog ...): per channel messages, rate, bytes, seq gaps "
             "(messages lost on the bus); duration; run info");
  cfg.options().add_options()("log", value<std::vector<std::string>>()->composing(),
                              "the LCM log file(s)");
  if (!cfg.parse(argc, argv)) return 0;
  if (!cfg.has("log")) throw ConfigError("evoloco-log stats: no LOG given (see --help)");
  const auto names = cfg.get<std::vector<std::string>>("log");
  const auto s = summarize_logs({names.begin(), names.end()});
  s.print(stdout);
  return s.error ? 1 : 0;
}

int log_export_command(int argc, const char* const* argv) {
  Config cfg("evoloco-log export",
             "writes OUT/<channel>.csv per channel with every field of the project's types "
             "(arrays as q[0].., archive cells in <channel>.cells.csv); foreign types are listed "
             "and skipped");
  add_log_option(cfg);
  cfg.options().add_options()("out", value<std::string>(), "output directory");
  add_filter_options(cfg);
  if (!cfg.parse(argc, argv)) return 0;
  if (!cfg.has("out")) throw ConfigError("evoloco-log export: --out DIR is required");
  const auto r = export_csv(log_path(cfg), {cfg.get<std::string>("out"), filter(cfg)});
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

int log_replay_command(int argc, const char* const* argv) {
  Config cfg("evoloco-log replay", "plays an LCM log onto the bus");
  add_log_option(cfg);
  cfg.options().add_options()(
      "speed", value<double>()->default_value(1.0),
      "playback speed: 1 real time, 2 twice as fast, 0 as fast as possible");
  add_filter_options(cfg);
  add_bus_options(cfg.options());
  if (!cfg.parse(argc, argv)) return 0;
  const double speed = cfg.get_in_range<double>("speed", 0, 1e6);
  LcmBus bus(bus_options(cfg));
  ::signal(SIGINT, on_signal);
  ::signal(SIGTERM, on_signal);
  const auto r = replay_log(log_path(cfg), bus, {speed, filter(cfg)}, &g_stop);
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

int log_verify_command(int argc, const char* const* argv,
                       const std::vector<VerifyProducerKind>& extra) {
  std::vector<VerifyProducerKind> kinds = extra;
  kinds.push_back(pd_hold_kind());
  std::string names;
  for (const auto& k : kinds) names += (names.empty() ? "" : ", ") + k.name;
  Config cfg("evoloco-log verify",
             "feeds the logged ROBOT_STATE stream to a command producer and compares what it "
             "computes with the logged ROBOT_COMMAND (paired by state_seq), reporting the first "
             "difference. Producers: controller (the controller library, configured by "
             "--controller_config as the process reads its config file and fed the logged "
             "POLICY_SELECT and EVOLOCO_ARCHIVE events; a lockstep run is reproduced exactly), "
             "pd_hold (joint PD to the robot's nominal stance, logger/pd_hold_producer.h).");
  add_log_option(cfg);
  cfg.options().add_options()  //
      ("producer", value<std::string>()->default_value("pd_hold"),
       ("command producer: " + names).c_str())                                              //
      ("tolerance", value<double>()->default_value(0.0), "absolute; 0: bit-exact")          //
      ("compare_seq", value<bool>()->default_value(false), "also compare command seq")      //
      ("compare_utime", value<bool>()->default_value(false), "also compare command utime")  //
      ("state_channel", value<std::string>()->default_value("ROBOT_STATE"), "")             //
      ("command_channel", value<std::string>()->default_value("ROBOT_COMMAND"), "");
  for (const auto& k : kinds) k.add_options(cfg.options());
  if (!cfg.parse(argc, argv)) return 0;
  VerifyOptions options;
  options.state_channel = cfg.get<std::string>("state_channel");
  options.command_channel = cfg.get<std::string>("command_channel");
  options.tolerance = cfg.get_in_range<double>("tolerance", 0, 1e300);
  options.compare_seq = cfg.get<bool>("compare_seq");
  options.compare_utime = cfg.get<bool>("compare_utime");
  const auto name = cfg.get<std::string>("producer");
  std::shared_ptr<const CommandProducer> producer;
  for (const auto& k : kinds) {
    if (k.name == name) producer = k.make(cfg, log_path(cfg), options);
  }
  if (!producer) cfg.fail("producer", "is not a known producer (known: " + names + ")");
  const auto r = verify_commands(log_path(cfg), *producer, options);
  std::printf("%s\n%s\n", r.summary().c_str(), r.ok() ? "verify: OK" : "verify: FAILED");
  return r.ok() ? 0 : 1;
}

}  // namespace evoloco
