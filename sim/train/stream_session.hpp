// What the training server drives (server.hpp): a live training session (train_session.hpp) or
// the replay of a recorded run (replay_session.hpp). The server paces step() to the wall clock,
// hands each client's text messages to receive() and sends what take_outbox() returns.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace ersa::train {

struct Outgoing {
  int client = -1;      // -1: every client
  std::string data;
  bool binary = false;  // wrist image (JPEG bytes)
};

class StreamSession {
 public:
  virtual ~StreamSession() = default;
  virtual int connect() = 0;  // returns the client id
  // A connection to `target` (the WebSocket's path and query): the client id, or < 0 to refuse it.
  virtual int connect_as(std::string_view target) {
    (void)target;
    return connect();
  }
  virtual void disconnect(int client) = 0;
  virtual bool is_hand(int client) const = 0;
  virtual void receive(int client, std::string_view text) = 0;
  virtual void step() = 0;  // one dt of the session's own clock
  virtual double time() const = 0;
  virtual double dt() const = 0;
  virtual void publish_due(bool behind) = 0;
  virtual std::vector<Outgoing> take_outbox() = 0;
  // Called after every step of a motion that blocks receive() (live sessions only).
  virtual void set_blocking_hook(std::function<void()> hook) = 0;
  virtual const std::vector<std::string>& log() const = 0;
  virtual std::int64_t state_messages() const = 0;
};

}  // namespace ersa::train
