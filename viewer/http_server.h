#pragma once
// The live viewer's server (Boost.Beast): the page over HTTP and the frames over a WebSocket,
// on one thread. Read-only: it answers GET and HEAD, and whatever a page sends on the
// WebSocket is read and thrown away; nothing it serves can command the robot.
//
//   GET /            the live page (page_builder.h, mode "live")
//   GET /stats.json  LiveCounters and the server's own counters
//   GET /robot.json  the robot JSON
//   WS  /ws          {"type": "hello"} first, then "frame" at the display rate and "archive"
//
// A page that cannot keep up gets frames dropped (counted), never queued without bound.
//
//   ViewerServer server({.bind = "127.0.0.1", .port = 0}, live);
//   std::printf("http://127.0.0.1:%u/\n", server.port());
//   server.run();   // until stop() (from any thread) or SIGINT/SIGTERM when handle_signals
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "viewer/live_frames.h"

namespace evoloco {

struct ServerOptions {
  std::string bind = "127.0.0.1";  // localhost only unless asked
  uint16_t port = 8765;            // 0: any free port (port() tells which)
  double rate_hz = 30;             // frames per second sent to each page
  int max_clients = 16;            // more WebSocket clients are refused (503)
  int max_queue = 3;               // messages waiting per client; more are dropped
  double stats_every_s = 0;        // > 0: print a line of counters this often
  bool handle_signals = false;     // SIGINT/SIGTERM stop run()
};

struct ServerCounters {
  int64_t http_requests = 0;
  int64_t clients = 0;                  // WebSocket clients now
  int64_t clients_total = 0;            // since start
  int64_t client_drops = 0;             // messages dropped because a client was behind
  int64_t refused = 0;                  // requests refused (method, path, too many clients)
  int64_t ignored_client_messages = 0;  // WebSocket messages from pages, read and ignored
  nlohmann::json to_json() const;
};

class ViewerServer {
 public:
  /// Binds and listens; throws std::runtime_error naming the address when it cannot.
  ViewerServer(const ServerOptions& options, LiveFrames& live);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  uint16_t port() const;
  void run();
  void stop();
  ServerCounters counters() const;  // call from the run() thread or after run() returned

  struct Impl;  // the Asio/Beast side, in http_server.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace evoloco
