// The live server on a loopback port (any free one), with Beast clients: the page, the JSON
// documents, read-only refusals, and the WebSocket stream with drops counted.
#include "viewer/http_server.h"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "core/robot/robot_model.h"
#include "tests/support/beast_client.h"
#include "tests/support/subprocess.h"
#include "viewer/robot_json.h"

namespace evoloco {
namespace {

namespace http = boost::beast::http;
using namespace std::chrono_literals;

robot_state_t state(int64_t seq) {
  robot_state_t s{};
  s.utime = seq * 1000;
  s.seq = seq;
  s.num_joints = 12;
  s.joint_names.assign(12, "j");
  s.q = s.qd = s.tau = std::vector<double>(12, 0.0);
  s.base_quat_world[0] = 1;
  s.base_pos_world[2] = 0.5;
  return s;
}

class Server : public ::testing::Test {
 protected:
  void SetUp() override {
    server = std::make_unique<ViewerServer>(
        ServerOptions{.bind = "127.0.0.1", .port = 0, .rate_hz = 50}, live);
    thread = std::thread([this] { server->run(); });
  }
  void TearDown() override {
    server->stop();
    thread.join();
  }
  RobotModel model = RobotModel::load(testing::source_path("config/robots/anymal.ini"));
  LiveFrames live{robot_json(model), 50};
  std::unique_ptr<ViewerServer> server;
  std::thread thread;
};

TEST_F(Server, ServesTheLivePageAndTheRobot) {
  const auto page = testing::http_request(server->port(), "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("\"mode\":\"live\""), std::string::npos);
  EXPECT_NE(page.body.find("id=\"three-js\""), std::string::npos);
  const auto robot = testing::http_request(server->port(), "/robot.json");
  EXPECT_EQ(robot.status, 200);
  EXPECT_EQ(nlohmann::json::parse(robot.body).at("links").size(), 17u);
  const auto stats =
      nlohmann::json::parse(testing::http_request(server->port(), "/stats.json").body);
  EXPECT_EQ(stats.at("live").at("states"), 0);
}

TEST_F(Server, IsReadOnly) {
  EXPECT_EQ(testing::http_request(server->port(), "/", http::verb::post).status, 405);
  EXPECT_EQ(testing::http_request(server->port(), "/", http::verb::put).status, 405);
  EXPECT_EQ(testing::http_request(server->port(), "/nothing").status, 404);
  EXPECT_EQ(testing::http_request(server->port(), "/", http::verb::head).status, 200);
  // Whatever a page sends on the WebSocket is ignored: it still gets frames.
  testing::WsClient ws(server->port());
  ASSERT_TRUE(ws.read(5s));  // hello
  ws.send(R"({"command": "walk", "cell": 3})");
  live.on_state(state(1));
  const auto m = ws.read(5s);
  ASSERT_TRUE(m);
  EXPECT_EQ(nlohmann::json::parse(*m).at("type"), "frame");
}

TEST_F(Server, StreamsFramesAtTheDisplayRateAndCountsDrops) {
  testing::WsClient ws(server->port());
  const auto hello = ws.read(5s);
  ASSERT_TRUE(hello);
  const auto h = nlohmann::json::parse(*hello);
  EXPECT_EQ(h.at("type"), "hello");
  EXPECT_EQ(h.at("config").at("robot").at("links").size(), 17u);
  // The bus side publishes much faster than the display rate.
  std::atomic<bool> stop{false};
  std::atomic<int64_t> published{0};
  std::thread bus([&] {
    for (int64_t i = 1; !stop.load(); ++i) {
      live.on_state(state(i));
      published = i;
      std::this_thread::sleep_for(200us);
    }
  });
  int frames = 0;
  int64_t last_seq = 0;
  while (frames < 10) {
    const auto m = ws.read(5s);
    ASSERT_TRUE(m) << "no frame within 5 s";
    const auto j = nlohmann::json::parse(*m);
    if (j.at("type") != "frame") continue;
    const int64_t seq = j.at("frame").at("seq");
    EXPECT_GT(seq, last_seq);
    last_seq = seq;
    ++frames;
  }
  stop = true;
  bus.join();
  const auto c = live.counters();
  EXPECT_GT(c.dropped, 0) << "states between frames are dropped";
  EXPECT_LT(c.frames, c.states);
  EXPECT_EQ(c.states, published.load());
}

TEST(ServerOptions, AnAddressInUseIsNamed) {
  auto model = RobotModel::load(testing::source_path("config/robots/anymal.ini"));
  LiveFrames live(robot_json(model), 30);
  ViewerServer first({.bind = "127.0.0.1", .port = 0}, live);
  try {
    ViewerServer second({.bind = "127.0.0.1", .port = first.port()}, live);
    FAIL() << "a second server on the same port";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(first.port())),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ViewerServer({.bind = "not-an-address", .port = 0}, live), std::runtime_error);
}

}  // namespace
}  // namespace evoloco
