// evoloco-viewer: the robot in a browser, live. Subscribes to ROBOT_STATE, SRBD_REFERENCE,
// CONTROLLER_STATUS and EVOLOCO_ARCHIVE and serves the page at http://BIND:PORT/ (docs/viewer.md).
#include <evoloco/archive_t.hpp>

#include <atomic>
#include <cstdio>
#include <thread>

#include "core/archive/archive_file.h"
#include "core/config/config.h"
#include "core/robot/robot_model.h"
#include "core/transport/lcm_bus.h"
#include "viewer/http_server.h"
#include "viewer/live_frames.h"
#include "viewer/robot_json.h"

int main(int argc, char** argv) {
  return evoloco::run_main("evoloco-viewer", [&] {
    using evoloco::po::value;
    evoloco::Config cfg("evoloco-viewer",
                        "serves a 3D view of the running robot at http://BIND:PORT/ (HTTP + "
                        "WebSocket, read-only): the robot from its URDF, the SRBD reference, "
                        "footholds, contact forces, the path, the controller's mode and the "
                        "archive map. Frames go to the pages at the display rate; states in "
                        "between are dropped and counted, so the viewer never holds up the bus.");
    cfg.options().add_options()  //
        ("viewer.bind", value<std::string>()->default_value("127.0.0.1"),
         "address to listen on (127.0.0.1: this machine only; 0.0.0.0 shows it to the network)")  //
        ("viewer.port", value<int>()->default_value(8765), "TCP port; 0 picks a free one")        //
        ("viewer.rate_hz", value<double>()->default_value(30.0),
         "frames per second sent to each page")                                   //
        ("viewer.max_clients", value<int>()->default_value(16), "pages at once")  //
        ("viewer.stats_s", value<double>()->default_value(10.0),
         "print the counters every S seconds (0: never)")  //
        ("robot", value<std::string>()->default_value("config/robots/anymal.ini"),
         "robot description (URDF, trunk, feet)")  //
        ("archive", value<std::string>()->default_value(""),
         "archive file drawn as the archive map until one arrives on EVOLOCO_ARCHIVE");
    evoloco::add_bus_options(cfg.options());
    if (!cfg.parse(argc, argv)) return 0;

    const auto robot =
        evoloco::RobotModel::load(evoloco::resolve_project_path(cfg.get_path("robot")));
    evoloco::ServerOptions options;
    options.bind = cfg.get<std::string>("viewer.bind");
    options.port = static_cast<uint16_t>(cfg.get_in_range<int>("viewer.port", 0, 65535));
    options.rate_hz = cfg.get_in_range<double>("viewer.rate_hz", 0.1, 1000);
    options.max_clients = cfg.get_in_range<int>("viewer.max_clients", 1, 1000);
    options.stats_every_s = cfg.get_in_range<double>("viewer.stats_s", 0, 1e6);
    options.handle_signals = true;

    evoloco::LiveFrames live(evoloco::robot_json(robot), options.rate_hz);
    if (const auto a = cfg.get<std::string>("archive"); !a.empty()) {
      live.on_archive(evoloco::load_archive(cfg.get_path("archive")));
    }
    evoloco::LcmBus bus(evoloco::bus_options(cfg));
    using evoloco::controller_status_t, evoloco::robot_state_t, evoloco::srbd_reference_t;
    auto s1 = bus.subscribe<robot_state_t>(
        "ROBOT_STATE", [&](const robot_state_t& m, int64_t) { live.on_state(m); });
    auto s2 = bus.subscribe<srbd_reference_t>(
        "SRBD_REFERENCE", [&](const srbd_reference_t& m, int64_t) { live.on_reference(m); });
    auto s3 = bus.subscribe<controller_status_t>(
        "CONTROLLER_STATUS", [&](const controller_status_t& m, int64_t) { live.on_status(m); });
    auto s4 = bus.subscribe_raw("EVOLOCO_ARCHIVE", [&](const lcm::ReceiveBuffer& rb) {
      try {
        live.on_archive(evoloco::decode_archive(rb.data, rb.data_size, "EVOLOCO_ARCHIVE message"));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "evoloco-viewer: ignored an archive: %s\n", e.what());
      }
    });

    evoloco::ViewerServer server(options, live);
    std::printf("evoloco-viewer: serving http://%s:%u/ (robot %s, %d links; LCM %s; read-only)\n",
                options.bind.c_str(), server.port(), robot.name().c_str(),
                static_cast<int>(evoloco::robot_json(robot).at("links").size()), bus.url().c_str());
    std::fflush(stdout);

    // The bus on its own thread: the handlers only copy into LiveFrames' slots.
    std::atomic<bool> stop{false};
    std::atomic<bool> bus_failed{false};
    std::thread lcm_thread([&] {
      try {
        while (!stop.load()) bus.handle_timeout_ms(100);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "evoloco-viewer: error: the bus failed: %s\n", e.what());
        bus_failed.store(true);
        server.stop();
      }
    });
    server.run();
    stop.store(true);
    lcm_thread.join();
    if (bus_failed.load()) return 1;
    const auto c = live.counters();
    std::printf("evoloco-viewer: exit: states %lld, frames %lld, dropped %lld, lost %lld\n",
                static_cast<long long>(c.states), static_cast<long long>(c.frames),
                static_cast<long long>(c.dropped), static_cast<long long>(c.lost));
    return 0;
  });
}
