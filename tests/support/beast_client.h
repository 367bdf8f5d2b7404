#pragma once
// Test clients for evoloco-viewer, on Boost.Beast: one HTTP request, and a WebSocket that
// reads messages. Blocking, with timeouts, header-only (only the viewer tests include it).
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <optional>
#include <string>

namespace evoloco::testing {

struct HttpReply {
  int status = 0;
  std::string content_type;
  std::string body;
};

inline HttpReply http_request(uint16_t port, const std::string& target,
                              boost::beast::http::verb verb = boost::beast::http::verb::get,
                              const std::string& host = "127.0.0.1") {
  namespace beast = boost::beast;
  namespace http = beast::http;
  boost::asio::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(std::chrono::seconds(10));
  stream.connect(boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address(host), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, host);
  req.keep_alive(false);
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response_parser<http::string_body> parser;
  parser.skip(verb == http::verb::head);  // a reply to HEAD has a length but no body
  http::read(stream, buffer, parser);
  const auto& res = parser.get();
  beast::error_code ec;
  stream.socket().shutdown(boost::asio::ip::tcp::socket::shutdown_both, ec);
  return {static_cast<int>(res.result_int()), std::string(res[http::field::content_type]),
          res.body()};
}

class WsClient {
 public:
  explicit WsClient(uint16_t port, const std::string& target = "/ws") : ws_(io_) {
    namespace beast = boost::beast;
    beast::get_lowest_layer(ws_).expires_after(std::chrono::seconds(10));
    beast::get_lowest_layer(ws_).connect(
        boost::asio::ip::tcp::endpoint(boost::asio::ip::make_address("127.0.0.1"), port));
    beast::get_lowest_layer(ws_).expires_never();
    ws_.handshake("127.0.0.1:" + std::to_string(port), target);
  }
  /// The next text message; nullopt after `timeout` or when the connection closed.
  std::optional<std::string> read(std::chrono::milliseconds timeout) {
    namespace beast = boost::beast;
    std::optional<std::string> out;
    buffer_.clear();
    ws_.async_read(buffer_, [&](beast::error_code ec, size_t) {
      if (!ec) out = beast::buffers_to_string(buffer_.data());
    });
    io_.restart();
    io_.run_for(timeout);
    if (!io_.stopped()) {  // timed out: cancel the read and let it finish
      beast::get_lowest_layer(ws_).cancel();
      io_.restart();
      io_.run();
    }
    return out;
  }
  void send(const std::string& text) { ws_.write(boost::asio::buffer(text)); }

 private:
  boost::asio::io_context io_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
};

}  // namespace evoloco::testing
