#include "train/server.hpp"

#include <utility>  // before Boost.Asio, which uses std::exchange without it
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

namespace ersa::train {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

std::string mime_type(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".yaml") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// Inbound event from the network thread to the simulation loop.
struct Inbound {
  enum Kind { Connect, Disconnect, Message } kind;
  int conn = 0;
  std::string text;
};

}  // namespace

struct Server::Impl {
  ServerConfig cfg;
  StreamSession& session;
  asio::io_context io;
  tcp::acceptor acceptor{io};
  std::mutex mu;
  std::deque<Inbound> inbound;
  std::vector<std::string> net_log;
  int next_conn = 1;

  struct Ws;
  std::map<int, std::shared_ptr<Ws>> sockets;  // network thread only

  Impl(ServerConfig c, StreamSession& s) : cfg(std::move(c)), session(s) {}

  void push(Inbound e) {
    std::lock_guard<std::mutex> l(mu);
    inbound.push_back(std::move(e));
  }
  void note(std::string s) {
    std::lock_guard<std::mutex> l(mu);
    net_log.push_back(std::move(s));
  }

  // ------------------------------------------------------------------ WebSocket connection
  struct Ws : std::enable_shared_from_this<Ws> {
    Impl& impl;
    websocket::stream<beast::tcp_stream> ws;
    int id;
    std::string target;  // the upgrade's path and query (the lab's page key)
    beast::flat_buffer buf;
    std::deque<std::pair<std::shared_ptr<const std::string>, bool>> queue;
    bool closed = false;
    Ws(Impl& i, tcp::socket&& s, int id_) : impl(i), ws(std::move(s)), id(id_) {}

    void start(http::request<http::string_body> req) {
      target = std::string(req.target());
      ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws.read_message_max(impl.cfg.max_ws_message_bytes);
      ws.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
        if (ec) return self->impl.note("websocket accept failed: " + ec.message());
        self->impl.sockets[self->id] = self;
        self->impl.push({Inbound::Connect, self->id, self->target});
        self->read();
      });
    }
    void read() {
      ws.async_read(buf, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return self->close(ec);
        if (!self->ws.got_text()) {
          self->impl.push({Inbound::Message, self->id, std::string("\x01binary frame")});
        } else {
          self->impl.push({Inbound::Message, self->id, beast::buffers_to_string(self->buf.data())});
        }
        self->buf.consume(self->buf.size());
        self->read();
      });
    }
    void close(beast::error_code ec) {
      if (closed) return;
      closed = true;
      if (ec != websocket::error::closed) impl.note("connection " + std::to_string(id) + " ended: " + ec.message());
      impl.sockets.erase(id);
      impl.push({Inbound::Disconnect, id, {}});
    }
    void send(std::shared_ptr<const std::string> msg, bool binary) {
      if (closed) return;
      if (queue.size() >= impl.cfg.max_queued_per_client) queue.erase(queue.begin() + 1);  // a slow page loses old frames
      queue.emplace_back(std::move(msg), binary);
      if (queue.size() == 1) write();
    }
    void write() {
      ws.binary(queue.front().second);
      ws.async_write(asio::buffer(*queue.front().first), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return self->close(ec);
        self->queue.pop_front();
        if (!self->queue.empty()) self->write();
      });
    }
  };

  // ------------------------------------------------------------------ HTTP connection
  struct Http : std::enable_shared_from_this<Http> {
    Impl& impl;
    beast::tcp_stream stream;
    beast::flat_buffer buf;
    http::request<http::string_body> req;
    Http(Impl& i, tcp::socket&& s) : impl(i), stream(std::move(s)) {}

    void read() {
      req = {};
      stream.expires_after(std::chrono::seconds(30));
      http::async_read(stream, buf, req, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return;
        if (websocket::is_upgrade(self->req)) {
          if (self->impl.cfg.accept_ws && !self->impl.cfg.accept_ws(std::string(self->req.target()))) {
            self->impl.note("websocket refused: " + std::string(self->req.target()).substr(0, 40) + " (no valid key)");
            return self->respond(http::status::forbidden);
          }
          auto ws = std::make_shared<Ws>(self->impl, self->stream.release_socket(), self->impl.next_conn++);
          ws->start(std::move(self->req));
          return;
        }
        self->respond();
      });
    }
    void respond(std::optional<http::status> status = std::nullopt) {
      auto res = std::make_shared<http::response<http::string_body>>();
      res->version(req.version());
      res->keep_alive(req.keep_alive());
      res->set(http::field::server, "ersa-train");
      res->set(http::field::cache_control, "no-store");
      std::string target(req.target());
      if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
      std::string file;
      if (status) {
        res->result(*status);
        res->set(http::field::content_type, "text/plain");
        res->body() = "forbidden: this page needs its key\n";
      } else if (req.method() != http::verb::get && req.method() != http::verb::head) {
        res->result(http::status::method_not_allowed);
      } else if (target.find("..") != std::string::npos || target.empty() || target[0] != '/') {
        res->result(http::status::bad_request);
      } else {
        if (target == "/") target = "/index.html";
        if (target.rfind("/three/", 0) == 0) file = impl.cfg.three_root + target.substr(6);
        else file = impl.cfg.web_root + target;
        std::ifstream f(file, std::ios::binary);
        if (f) {
          std::ostringstream ss;
          ss << f.rdbuf();
          res->result(http::status::ok);
          res->set(http::field::content_type, mime_type(file));
          if (req.method() == http::verb::get) res->body() = ss.str();
        } else {
          res->result(http::status::not_found);
          res->set(http::field::content_type, "text/plain");
          res->body() = "not found: " + target + "\n";
        }
      }
      res->prepare_payload();
      http::async_write(stream, *res, [self = shared_from_this(), res](beast::error_code ec, std::size_t) {
        if (ec || !res->keep_alive()) {
          beast::error_code ignored;
          self->stream.socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        self->read();
      });
    }
  };

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
      // Small messages both ways (drags in, states out): without TCP_NODELAY, Nagle's algorithm
      // holds a state back until the page's delayed ACK, tens of ms of input-to-motion latency.
      beast::error_code nd;
      if (!ec) s.set_option(tcp::no_delay(true), nd);
      if (!ec) std::make_shared<Http>(*this, std::move(s))->read();
      if (acceptor.is_open()) accept();
    });
  }
};

Server::Server(ServerConfig config, StreamSession& session) : impl_(std::make_unique<Impl>(std::move(config), session)) {}
Server::~Server() = default;

unsigned short Server::listen() {
  auto& I = *impl_;
  beast::error_code ec;
  const auto addr = asio::ip::make_address(I.cfg.bind, ec);
  if (ec) throw std::runtime_error("--bind " + I.cfg.bind + ": not an IP address");
  const tcp::endpoint ep(addr, I.cfg.port);
  I.acceptor.open(ep.protocol(), ec);
  if (!ec) I.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) I.acceptor.bind(ep, ec);
  if (!ec) I.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + I.cfg.bind + ":" + std::to_string(I.cfg.port) + ": " + ec.message());
  I.accept();
  return I.acceptor.local_endpoint().port();
}

void Server::run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log) {
  auto& I = *impl_;
  using clock = std::chrono::steady_clock;
  auto guard = asio::make_work_guard(I.io);
  std::thread net([&] { I.io.run(); });
  const auto wall0 = clock::now();
  auto wall = [&] { return std::chrono::duration<double>(clock::now() - wall0).count(); };
  Pacer pacer(I.session.dt(), I.cfg.pacer);
  pacer.start(wall(), I.session.time());
  std::map<int, int> client_of;  // connection -> session client
  std::size_t log_seen = 0;
  std::int64_t dropped_seen = 0;
  double last_drop_wall = -1e9;

  auto flush = [&] {
    for (auto& o : I.session.take_outbox()) {
      auto msg = std::make_shared<const std::string>(std::move(o.data));
      // Only to connections the session knows (a page connected a moment ago gets its hello and
      // scene before any broadcast).
      std::vector<int> conns;
      for (auto& [c, cl] : client_of)
        if (o.client < 0 || cl == o.client) conns.push_back(c);
      if (conns.empty()) continue;
      asio::post(I.io, [&I, msg, conns = std::move(conns), bin = o.binary] {
        for (int c : conns)
          if (auto it = I.sockets.find(c); it != I.sockets.end()) it->second->send(msg, bin);
      });
    }
    const auto& L = I.session.log();
    for (; log_seen < L.size(); ++log_seen) log(L[log_seen]);
    std::vector<std::string> nl;
    {
      std::lock_guard<std::mutex> l(I.mu);
      nl.swap(I.net_log);
    }
    for (auto& s : nl) log(s);
  };
  // During a blocking robot motion (RUN, restore, gripper) the session steps inside the
  // programmer: pace those steps too, and stream the state so the view follows.
  I.session.set_blocking_hook([&] {
    const double ahead = pacer.ahead(wall(), I.session.time());
    if (ahead > 0.002) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    I.session.publish_due(false);
    flush();
  });

  while (!stop.load()) {
    std::deque<Inbound> in;
    {
      std::lock_guard<std::mutex> l(I.mu);
      in.swap(I.inbound);
    }
    const double handle0 = wall();
    for (auto& e : in) {
      if (e.kind == Inbound::Connect) {
        const int c = I.session.connect_as(e.text);
        if (c < 0) {
          log("connection " + std::to_string(e.conn) + ": refused by the session");
          asio::post(I.io, [&I, conn = e.conn] {
            if (auto it = I.sockets.find(conn); it != I.sockets.end())
              it->second->ws.async_close(websocket::close_code::policy_error, [](beast::error_code) {});
          });
          continue;
        }
        client_of[e.conn] = c;
        log("connection " + std::to_string(e.conn) + ": " + (I.session.is_hand(c) ? "hand" : "viewer"));
      } else if (e.kind == Inbound::Disconnect) {
        if (auto it = client_of.find(e.conn); it != client_of.end()) {
          I.session.disconnect(it->second);
          client_of.erase(it);
          log("connection " + std::to_string(e.conn) + ": closed");
        }
      } else if (auto it = client_of.find(e.conn); it != client_of.end()) {
        // One message must not end the session (and lose what the trainee taught): a failure
        // while handling it is logged and the message dropped.
        try {
          I.session.receive(it->second, e.text);
        } catch (const std::exception& ex) {
          log("connection " + std::to_string(e.conn) + ": message not handled (" + ex.what() + "): " + e.text.substr(0, 200));
        }
      }
    }
    // A message that blocked the loop (Score runs a whole test schedule) is a pause, not a lag.
    if (wall() - handle0 > 0.2) pacer.resync(wall(), I.session.time());
    const std::int64_t n = pacer.steps_due(wall(), I.session.time());
    const auto t0 = clock::now();
    for (std::int64_t k = 0; k < n; ++k) I.session.step();
    stats_.step_busy_s += std::chrono::duration<double>(clock::now() - t0).count();
    stats_.steps += n;
    // "Cannot keep up" is a backlog dropped within the last second (a short catch-up is not).
    if (pacer.dropped_batches() != dropped_seen) {
      dropped_seen = pacer.dropped_batches();
      last_drop_wall = wall();
      ++stats_.behind_batches;
    }
    I.session.publish_due(wall() - last_drop_wall < 1.0);
    flush();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  stats_.wall_s = wall();
  stats_.state_messages = I.session.state_messages();
  I.session.set_blocking_hook(nullptr);
  asio::post(I.io, [&I] {
    beast::error_code ec;
    I.acceptor.close(ec);
    for (auto& [c, s] : I.sockets) s->ws.async_close(websocket::close_code::going_away, [](beast::error_code) {});
  });
  guard.reset();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  I.io.stop();
  net.join();
}

}  // namespace ersa::train
