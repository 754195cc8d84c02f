#include "train/protocol.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "ersa/json_fields.hpp"

namespace ersa::train {
namespace {

using nlohmann::json;

bool finite_vec3(const json& j, std::array<double, 3>& out) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) return false;
    out[i] = j[i].get<double>();
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

Parsed drop(std::string why) { return Parsed{std::nullopt, std::move(why)}; }

}  // namespace

std::string_view type_name(const ClientPayload& p) {
  static constexpr std::string_view names[] = {"grab", "drag", "release", "button", "hint", "tutorial", "score", "ping", "seek", "play"};
  return names[p.index()];
}

Parsed parse_client_message(std::string_view text, std::int64_t& last_seq, const ProtocolConfig& cfg) {
  if (text.size() > cfg.max_message_bytes)
    return drop("oversized message (" + std::to_string(text.size()) + " bytes > " + std::to_string(cfg.max_message_bytes) + ")");
  if (json_fields::json_depth_exceeded(text) != std::string_view::npos)
    return drop("arrays/objects nested deeper than " + std::to_string(json_fields::kMaxJsonDepth) + " levels");
  json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return drop("malformed JSON");
  if (!j.is_object()) return drop("message is not a JSON object");
  if (!j.contains("type") || !j["type"].is_string()) return drop("missing string field 'type'");
  if (!j.contains("seq") || !j["seq"].is_number_integer()) return drop("missing integer field 'seq'");
  const std::string type = j["type"].get<std::string>();
  const std::int64_t seq = j["seq"].get<std::int64_t>();
  if (seq <= last_seq)
    return drop("out-of-order message: seq " + std::to_string(seq) + " after " + std::to_string(last_seq));
  ClientMessage m;
  m.seq = seq;
  if (type == "grab") {
    Grab g;
    if (!j.contains("point") || !finite_vec3(j["point"], g.point)) return drop("grab: 'point' must be three finite numbers");
    for (double v : g.point)
      if (std::abs(v) > 5.0) return drop("grab: 'point' outside the cell");
    m.payload = g;
  } else if (type == "drag") {
    Drag d;
    if (!j.contains("offset") || !finite_vec3(j["offset"], d.offset)) return drop("drag: 'offset' must be three finite numbers");
    if (std::hypot(d.offset[0], d.offset[1], d.offset[2]) > cfg.max_offset_m) return drop("drag: 'offset' too large");
    if (j.contains("twist")) {
      if (!j["twist"].is_number() || !std::isfinite(j["twist"].get<double>())) return drop("drag: 'twist' must be a finite number");
      d.twist = j["twist"].get<double>();
      if (std::abs(d.twist) > cfg.max_twist_rad) return drop("drag: 'twist' too large");
    }
    if (j.contains("tilt")) {
      if (!j["tilt"].is_number() || !std::isfinite(j["tilt"].get<double>())) return drop("drag: 'tilt' must be a finite number");
      d.tilt = j["tilt"].get<double>();
      if (std::abs(d.tilt) > cfg.max_tilt_rad) return drop("drag: 'tilt' too large");
    }
    m.payload = d;
  } else if (type == "release") {
    m.payload = Release{};
  } else if (type == "button") {
    if (!j.contains("button") || !j["button"].is_string()) return drop("button: missing string field 'button'");
    const std::string name = j["button"].get<std::string>();
    const auto command = ersa::command_kind_from_button(name);
    if (!command) return drop("button: unknown button '" + name + "'");
    m.payload = Button{*command};
  } else if (type == "hint") {
    m.payload = HintRequest{};
  } else if (type == "tutorial") {
    if (!j.contains("action") || !j["action"].is_string()) return drop("tutorial: missing string field 'action'");
    TutorialAction a{j["action"].get<std::string>()};
    if (a.action != "start" && a.action != "skip" && a.action != "stop") return drop("tutorial: unknown action '" + a.action + "'");
    m.payload = a;
  } else if (type == "score") {
    m.payload = ScoreRequest{};
  } else if (type == "ping") {
    Ping p;
    if (j.contains("t") && j["t"].is_number()) p.client_time = j["t"].get<double>();
    m.payload = p;
  } else if (type == "seek") {
    if (!j.contains("t") || !j["t"].is_number() || !std::isfinite(j["t"].get<double>())) return drop("seek: 't' must be a finite number");
    const double t = j["t"].get<double>();
    if (t < -1.0 || t > 1e7) return drop("seek: 't' outside [-1, 1e7] s");
    m.payload = Seek{t};
  } else if (type == "play") {
    Play p;
    if (!j.contains("playing") || !j["playing"].is_boolean()) return drop("play: missing boolean field 'playing'");
    p.playing = j["playing"].get<bool>();
    if (j.contains("speed")) {
      if (!j["speed"].is_number() || !std::isfinite(j["speed"].get<double>())) return drop("play: 'speed' must be a finite number");
      p.speed = j["speed"].get<double>();
      if (!(p.speed > 0.0 && p.speed <= 16.0)) return drop("play: 'speed' outside (0, 16]");
    }
    m.payload = p;
  } else {
    return drop("unknown message type '" + type + "'");
  }
  last_seq = seq;
  return Parsed{std::move(m), {}};
}

}  // namespace ersa::train
