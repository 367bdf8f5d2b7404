#include "controller/log_producer/controller_log_producer.h"

#include <map>

#include "controller/controller.h"
#include "controller/controller_options.h"
#include "core/archive/archive_file.h"
#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "core/transport/message_codec.h"
#include "logger/log_reader.h"

namespace evoloco {

namespace {

// What the producer's functions use; the producer lives inside it.
struct ControllerReplay {
  RobotModel robot;
  Controller controller;
  std::map<int64_t, int> answers;  // state seq -> logged commands answering it
  CommandProducer producer;

  ControllerReplay(RobotModel r, const Config& cfg, const std::string& robot_file)
      : robot(std::move(r)), controller(robot, controller_params(cfg, robot, robot_file)) {}
};

// The logged commands per state seq.
std::map<int64_t, int> count_answers(const std::filesystem::path& log,
                                     const std::string& command_channel) {
  std::map<int64_t, int> answers;
  LogReader reader(log);
  while (const auto e = reader.next()) {
    if (e->channel != command_channel) continue;
    joint_command_t c;
    if (decode_message(e->data.data(), e->data.size(), c) == DecodeStatus::kOk) {
      ++answers[c.state_seq];
    }
  }
  return answers;
}

}  // namespace

std::shared_ptr<const CommandProducer> make_controller_log_producer(
    const std::filesystem::path& controller_config, const std::string& archive_file,
    const std::filesystem::path& log, const std::string& command_channel) {
  Config cfg("evoloco-log verify: controller config", "the controller's configuration");
  add_bus_options(cfg.options());
  add_controller_process_options(cfg.options());
  const std::string config_arg = controller_config.string();
  const char* argv[] = {"evoloco-log verify", "--config", config_arg.c_str()};
  cfg.parse(3, argv);
  ControllerProcessSettings settings = controller_process_settings(cfg);
  if (!archive_file.empty()) settings.archive_file = archive_file;

  auto replay = std::make_shared<ControllerReplay>(RobotModel::load(settings.robot_file), cfg,
                                                   settings.robot_file);
  start_controller(replay->controller, settings);
  replay->answers = count_answers(log, command_channel);
  ControllerReplay* r = replay.get();
  replay->producer.command_for = [r](const robot_state_t& s) -> std::optional<joint_command_t> {
    const auto it = r->answers.find(s.seq);
    if (it == r->answers.end() || it->second == 0) return std::nullopt;
    --it->second;
    return r->controller.tick(s);
  };
  replay->producer.observe = [r](const LogEventView& e) {
    if (e.channel == "POLICY_SELECT") {
      policy_select_t m;
      if (decode_message(e.data.data(), e.data.size(), m) == DecodeStatus::kOk) {
        r->controller.request(m);
      }
    } else if (e.channel == "EVOLOCO_ARCHIVE") {
      try {
        const auto a = decode_archive(e.data.data(), e.data.size(), "logged archive");
        if (!r->controller.archive() || r->controller.archive()->archive_id != a.archive_id) {
          r->controller.set_archive(a);
        }
      } catch (const std::exception&) {
        // The process ignored it too (it reports and carries on).
      }
    }
  };
  return std::shared_ptr<const CommandProducer>(replay, &replay->producer);
}

VerifyProducerKind controller_verify_producer() {
  VerifyProducerKind k;
  k.name = "controller";
  k.add_options = [](po::options_description& o) {
    o.add_options()  //
        ("controller_config", po::value<std::string>()->default_value("config/controller.ini"),
         "controller producer: the controller's config file as used in the run")  //
        ("archive", po::value<std::string>()->default_value(""),
         "controller producer: archive file loaded at start (as --archive of the run); "
         "EVOLOCO_ARCHIVE events in the log are applied too");
  };
  k.make = [](const Config& cfg, const std::filesystem::path& log, const VerifyOptions& options) {
    const std::string archive =
        cfg.get<std::string>("archive").empty() ? "" : cfg.get_path("archive").string();
    return make_controller_log_producer(cfg.get_path("controller_config"), archive, log,
                                        options.command_channel);
  };
  return k;
}

}  // namespace evoloco
