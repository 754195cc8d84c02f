// The training page's WebSocket messages (docs/training.md, "Protocol"). Client -> server messages
// are small JSON objects with a type and a per-connection sequence number; parse_client_message
// checks size, syntax, fields and order and says why it drops one. The server -> page messages
// are declared in page_messages.hpp. Nothing here knows sockets.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "ersa/feedback.hpp"

namespace ersa::train {

struct ProtocolConfig {
  std::size_t max_message_bytes = 4096;  // the page's messages are < 300 bytes; anything larger is junk
  double max_offset_m = 1.0;             // |drag offset| beyond this is not a mouse on this cell
  double max_twist_rad = 3.2;
  double max_tilt_rad = 1.6;
};

// Press on the robot: the grabbed point in the world frame.
struct Grab {
  std::array<double, 3> point{};
};
// The hand moved: offset of the mouse's point from the grabbed point (world frame), and the twist
// about the flange axis accumulated while grabbing (+: clockwise seen from above, as twist_cw).
struct Drag {
  std::array<double, 3> offset{};
  double twist = 0.0;
  double tilt = 0.0;  // rad: the page's nod of the tool axis (the point gesture)
};
struct Release {};
struct Button {
  ersa::CommandKind command = ersa::CommandKind::Branch;  // sent by its button name (ersa::button_names())
};
struct HintRequest {};
struct TutorialAction {
  std::string action;  // "start" | "skip" | "stop"
};
struct ScoreRequest {};
struct Ping {
  double client_time = 0.0;  // echoed back (round-trip time in the page)
};

// Replay only (`ersa train --replay`): go to a time of the recording; play or pause it.
struct Seek {
  double t = 0.0;  // s, clamped to the recording by the replay
};
struct Play {
  bool playing = true;
  double speed = 1.0;  // playback speed, (0, 16]
};

using ClientPayload = std::variant<Grab, Drag, Release, Button, HintRequest, TutorialAction, ScoreRequest, Ping, Seek, Play>;

struct ClientMessage {
  std::int64_t seq = 0;
  ClientPayload payload;
};

// The result of parsing: a message, or the reason it was dropped.
struct Parsed {
  std::optional<ClientMessage> message;
  std::string drop_reason;
};

// Parses one text frame. `last_seq` is the connection's last accepted sequence number (updated
// when the message is accepted): a sequence number not above it is out of order and dropped.
Parsed parse_client_message(std::string_view text, std::int64_t& last_seq, const ProtocolConfig& config = {});

std::string_view type_name(const ClientPayload& p);

}  // namespace ersa::train
