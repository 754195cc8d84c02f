// The training server's plumbing (Boost.Beast): static files over HTTP and one WebSocket per page.
// The network runs on its own thread; the simulation loop runs in the caller's thread, paced to
// the wall clock, and is the only one that touches the TrainSession. The two meet in a locked
// queue of inbound events and in posts of outbound messages to the network thread.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include "train/pacer.hpp"
#include "train/stream_session.hpp"

namespace ersa::train {

struct ServerConfig {
  std::string bind = "127.0.0.1";  // loopback only unless told otherwise
  unsigned short port = 8080;      // 0: any free port (tests)
  std::string web_root;            // web/ (index.html, train.js, ...)
  std::string three_root = "/usr/share/javascript/three";  // Debian libjs-three, served under /three/
  std::size_t max_ws_message_bytes = 65536;  // Beast closes a connection beyond this; smaller junk is dropped by the protocol
  std::size_t max_queued_per_client = 256;   // outbound backlog of a slow page (oldest dropped)
  PacerConfig pacer;
  // Whether a WebSocket upgrade to this target (path and query) is let in (runs on the network
  // thread; must be thread-safe): refused with 403. Empty: every one (ersa train, replay).
  std::function<bool(std::string_view target)> accept_ws;
};

class Server {
 public:
  Server(ServerConfig config, StreamSession& session);
  ~Server();
  // Binds and listens (throws std::runtime_error naming the address on failure); returns the port.
  unsigned short listen();
  // Runs the simulation loop until `stop` is set (network on a second thread); `log` gets each
  // log line (feedback, dropped messages, connections).
  void run(const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log);

  // Loop figures for the benchmark and the log.
  struct Stats {
    std::int64_t steps = 0, state_messages = 0, behind_batches = 0;
    double wall_s = 0, step_busy_s = 0;  // time spent stepping physics
  };
  const Stats& stats() const { return stats_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Stats stats_;
};

}  // namespace ersa::train
