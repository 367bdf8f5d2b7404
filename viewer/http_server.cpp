#include "viewer/http_server.h"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <cstdio>
#include <deque>
#include <stdexcept>
#include <vector>

#include "viewer/page_builder.h"

namespace evoloco {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using namespace std::chrono_literals;

}  // namespace

nlohmann::json ServerCounters::to_json() const {
  return {{"http_requests", http_requests},
          {"clients", clients},
          {"clients_total", clients_total},
          {"client_drops", client_drops},
          {"refused", refused},
          {"ignored_client_messages", ignored_client_messages}};
}

class WsSession;

struct ViewerServer::Impl {
  Impl(const ServerOptions& o, LiveFrames& l)
      : options(o), live(l), acceptor(io), frame_timer(io), stats_timer(io), signals(io) {}

  void accept();
  void on_frame_timer();
  void on_stats_timer();
  void broadcast(const std::shared_ptr<const std::string>& msg);

  // io first: destroyed last, after the sessions its handlers hold.
  net::io_context io{1};
  ServerOptions options;
  LiveFrames& live;
  tcp::acceptor acceptor;
  net::steady_timer frame_timer;
  net::steady_timer stats_timer;
  net::signal_set signals;
  std::chrono::steady_clock::time_point next_frame;
  std::vector<std::weak_ptr<WsSession>> sessions;
  ServerCounters counters;
};

// One WebSocket client: a bounded queue of messages to send; whatever it sends is discarded.
class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(tcp::socket&& socket, ViewerServer::Impl& server)
      : ws_(std::move(socket)), server_(server) {}

  void run(http::request<http::string_body> req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(64 * 1024);
    ws_.async_accept(req,
                     [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
  }

  void send(const std::shared_ptr<const std::string>& msg) {
    if (!open_) return;
    if (static_cast<int>(queue_.size()) >= server_.options.max_queue) {
      ++server_.counters.client_drops;
      return;
    }
    queue_.push_back(msg);
    if (!writing_) write_next();
  }
  bool open() const { return open_; }

 private:
  void on_accept(beast::error_code ec) {
    if (ec) return;
    open_ = true;
    ++server_.counters.clients;
    ++server_.counters.clients_total;
    server_.sessions.push_back(weak_from_this());
    send(std::make_shared<const std::string>(server_.live.hello()));
    read_next();
  }
  void read_next() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, size_t) {
      if (ec) return self->close();
      ++self->server_.counters.ignored_client_messages;  // read-only: never acted on
      self->buffer_.consume(self->buffer_.size());
      self->read_next();
    });
  }
  void write_next() {
    writing_ = true;
    ws_.text(true);
    // The message being written stays at the front of the queue (alive) until its handler.
    ws_.async_write(net::buffer(*queue_.front()),
                    [self = shared_from_this()](beast::error_code ec, size_t) {
                      self->queue_.pop_front();
                      if (ec) self->close();
                      if (!self->open_ || self->queue_.empty()) {
                        self->writing_ = false;
                        if (!self->open_) self->queue_.clear();
                        return;
                      }
                      self->write_next();
                    });
  }
  void close() {
    if (!open_) return;
    open_ = false;
    --server_.counters.clients;
    // Messages not yet started are dropped; one being written is released by its handler.
    if (writing_) {
      queue_.erase(queue_.begin() + 1, queue_.end());
    } else {
      queue_.clear();
    }
  }

  websocket::stream<beast::tcp_stream> ws_;
  ViewerServer::Impl& server_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> queue_;
  bool writing_ = false;
  bool open_ = false;
};

namespace {

// One HTTP connection: GET/HEAD of the page and the JSON documents, or the WebSocket upgrade.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket&& socket, ViewerServer::Impl& server)
      : stream_(std::move(socket)), server_(server) {}
  void run() { read_next(); }

 private:
  void read_next() {
    req_ = {};
    stream_.expires_after(30s);
    http::async_read(
        stream_, buffer_, req_,
        [self = shared_from_this()](beast::error_code ec, size_t) { self->on_read(ec); });
  }

  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    if (ec) return;
    ++server_.counters.http_requests;
    const std::string target(req_.target());
    if (websocket::is_upgrade(req_)) {
      if (target != "/ws") return respond(http::status::not_found, "text/plain", "no such path\n");
      if (server_.counters.clients >= server_.options.max_clients) {
        return respond(http::status::service_unavailable, "text/plain", "too many clients\n");
      }
      stream_.expires_never();
      std::make_shared<WsSession>(stream_.release_socket(), server_)->run(std::move(req_));
      return;
    }
    if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
      return respond(http::status::method_not_allowed, "text/plain",
                     "evoloco-viewer is read-only: GET and HEAD only\n");
    }
    const std::string path = target.substr(0, target.find('?'));
    if (path == "/" || path == "/index.html") {
      return respond(http::status::ok, "text/html; charset=utf-8",
                     build_page(server_.live.page_config()));
    }
    if (path == "/stats.json") {
      const nlohmann::json j{{"live", server_.live.counters().to_json()},
                             {"server", server_.counters.to_json()}};
      return respond(http::status::ok, "application/json", j.dump() + "\n");
    }
    if (path == "/robot.json") {
      return respond(http::status::ok, "application/json",
                     server_.live.page_config().at("robot").dump() + "\n");
    }
    respond(http::status::not_found, "text/plain", "no such path\n");
  }

  void respond(http::status status, const char* type, std::string body) {
    if (status != http::status::ok) ++server_.counters.refused;
    auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
    res->set(http::field::server, "evoloco-viewer");
    res->set(http::field::content_type, type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    res->keep_alive(req_.keep_alive());
    if (req_.method() == http::verb::head) {
      res->content_length(body.size());
    } else {
      res->body() = std::move(body);
      res->prepare_payload();
    }
    http::async_write(stream_, *res,
                      [self = shared_from_this(), res](beast::error_code ec, size_t) {
                        if (ec) return;
                        if (!res->keep_alive()) {
                          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
                          return;
                        }
                        self->read_next();
                      });
  }

  beast::tcp_stream stream_;
  ViewerServer::Impl& server_;
  beast::flat_buffer buffer_;
  http::request<http::string_body> req_;
};

}  // namespace

void ViewerServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
    if (!acceptor.is_open()) return;
    if (!ec) std::make_shared<HttpSession>(std::move(socket), *this)->run();
    accept();
  });
}

void ViewerServer::Impl::broadcast(const std::shared_ptr<const std::string>& msg) {
  std::erase_if(sessions, [](const std::weak_ptr<WsSession>& w) {
    const auto s = w.lock();
    return !s || !s->open();
  });
  for (const auto& w : sessions) {
    if (const auto s = w.lock()) s->send(msg);
  }
}

void ViewerServer::Impl::on_frame_timer() {
  if (auto archive = live.take_archive()) {
    broadcast(std::make_shared<const std::string>(std::move(*archive)));
  }
  if (auto frame = live.take_frame()) {
    broadcast(std::make_shared<const std::string>(std::move(*frame)));
  }
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / options.rate_hz));
  next_frame += period;
  const auto now = std::chrono::steady_clock::now();
  if (next_frame < now) next_frame = now + period;  // behind: skip, do not catch up
  frame_timer.expires_at(next_frame);
  frame_timer.async_wait([this](beast::error_code ec) {
    if (!ec) on_frame_timer();
  });
}

void ViewerServer::Impl::on_stats_timer() {
  const auto c = live.counters();
  std::printf(
      "evoloco-viewer: states %lld (lost on the bus %lld), frames %lld, dropped %lld, "
      "clients %lld, client drops %lld\n",
      static_cast<long long>(c.states), static_cast<long long>(c.lost),
      static_cast<long long>(c.frames), static_cast<long long>(c.dropped),
      static_cast<long long>(counters.clients), static_cast<long long>(counters.client_drops));
  std::fflush(stdout);
  stats_timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options.stats_every_s)));
  stats_timer.async_wait([this](beast::error_code ec) {
    if (!ec) on_stats_timer();
  });
}

ViewerServer::ViewerServer(const ServerOptions& options, LiveFrames& live)
    : impl_(std::make_unique<Impl>(options, live)) {
  if (!(options.rate_hz > 0 && options.rate_hz <= 1000)) {
    throw std::runtime_error("evoloco-viewer: the display rate must be in (0, 1000] Hz");
  }
  const std::string where = options.bind + ":" + std::to_string(options.port);
  try {
    const tcp::endpoint endpoint(net::ip::make_address(options.bind), options.port);
    auto& a = impl_->acceptor;
    a.open(endpoint.protocol());
    a.set_option(net::socket_base::reuse_address(true));
    a.bind(endpoint);
    a.listen(net::socket_base::max_listen_connections);
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("cannot listen on " + where + ": " + e.code().message());
  }
}

ViewerServer::~ViewerServer() = default;

uint16_t ViewerServer::port() const {
  return impl_->acceptor.local_endpoint().port();
}

void ViewerServer::run() {
  auto& s = *impl_;
  s.accept();
  s.next_frame = std::chrono::steady_clock::now();
  s.frame_timer.expires_at(s.next_frame);
  s.frame_timer.async_wait([&s](beast::error_code ec) {
    if (!ec) s.on_frame_timer();
  });
  if (s.options.stats_every_s > 0) {
    s.stats_timer.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(s.options.stats_every_s)));
    s.stats_timer.async_wait([&s](beast::error_code ec) {
      if (!ec) s.on_stats_timer();
    });
  }
  if (s.options.handle_signals) {
    s.signals.add(SIGINT);
    s.signals.add(SIGTERM);
    s.signals.async_wait([&s](beast::error_code ec, int) {
      if (!ec) s.io.stop();
    });
  }
  s.io.run();
}

void ViewerServer::stop() {
  impl_->io.stop();
}

ServerCounters ViewerServer::counters() const {
  return impl_->counters;
}

}  // namespace evoloco
