#include "train/replay_session.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <unistd.h>

#include "cell/world_scene.hpp"
#include "ersa/dot.hpp"
#include "ersa/feedback.hpp"
#include "ersa/program_json.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_data.hpp"
#include "train/page_messages.hpp"
#include "train/wrist_image.hpp"
#include "task/scenario_yaml.hpp"
#include "world/world.hpp"

namespace ersa::train {
namespace {

using nlohmann::json;

int state_index(const Program& p, const std::string& name) {
  for (std::size_t i = 0; i < p.states().size(); ++i)
    if (p.states()[i].name == name) return int(i);
  return -1;
}

// Each non-empty line of a JSONL file as an object, with "FILE:LINE: " for messages; a line that is
// not a JSON object is an error. `what` says what the file is, for a missing one.
template <class F>
void for_each_json_line(const std::string& path, const char* what, F&& f) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (" + what + ")");
  std::string s;
  int line = 0;
  while (std::getline(in, s)) {
    ++line;
    if (s.empty()) continue;
    const std::string at = path + ":" + std::to_string(line) + ": ";
    const json j = json::parse(s, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw std::runtime_error(at + "not a JSON object");
    f(j, at);
  }
}

double time_field(const json& j, const std::string& at) {
  if (!j.contains("t") || !j["t"].is_number() || !std::isfinite(j["t"].get<double>())) throw std::runtime_error(at + "t: expected a number");
  return j["t"].get<double>();
}

// DIR/trace.jsonl as `ersa run` writes it (one transition per line; docs/running.md).
std::vector<ReplayStep> read_trace(const std::string& path, const Program& program) {
  std::vector<ReplayStep> steps;
  for_each_json_line(path, "the run's transitions", [&](const json& j, const std::string& at) {
    if (j.contains("end") && !j.contains("t")) return;  // the run's last line: how it ended
    ReplayStep r;
    r.t = time_field(j, at);
    if (!steps.empty() && r.t < steps.back().t) throw std::runtime_error(at + "t: before the previous transition's");
    for (const char* f : {"from", "to"})
      if (!j.contains(f) || !j[f].is_string()) throw std::runtime_error(at + f + ": expected a state name");
    r.to_name = j["to"].get<std::string>();
    r.to = state_index(program, r.to_name);
    if (r.to < 0 || state_index(program, j["from"].get<std::string>()) < 0)
      throw std::runtime_error(at + "a state that is not in the run's program.json");
    if (j.contains("transition") && j["transition"].is_number_integer()) r.transition = j["transition"].get<int>();
    if (j.contains("step") && j["step"].is_number_integer()) r.step = j["step"].get<int>();
    steps.push_back(r);
  });
  return steps;
}

// DIR/feedback.jsonl of a teaching session (`ersa teach`, `ersa train`): every event for the page,
// and the programmer's state after each command that moved it (data.to of a new transition,
// data.state of an undo or a test run). States undone later are not in the final program.
void read_feedback(const std::string& path, const Program& program, std::vector<ReplayStep>& steps, std::vector<ReplayEvent>& events) {
  for_each_json_line(path, "the session's feedback", [&](const json& j, const std::string& at) {
    ReplayEvent e;
    e.t = time_field(j, at);
    if (!events.empty() && e.t < events.back().t) throw std::runtime_error(at + "t: before the previous event's");
    if (!j.contains("kind") || !j["kind"].is_string()) throw std::runtime_error(at + "kind: expected a string");
    e.kind = j["kind"].get<std::string>();
    if (j.contains("message") && j["message"].is_string()) e.message = j["message"].get<std::string>();
    if (events.size() >= 100000) throw std::runtime_error(at + "more than 100000 feedback events");
    events.push_back(e);
    // The programmer's state after the event, from the typed payload (ersa/feedback.hpp).
    const auto typed = feedback_event_from_json(j);
    if (!typed) throw std::runtime_error(at + typed.error().message);
    std::string to;
    int transition = -1;
    if (const auto* d = typed->get<TransitionTaught>()) {
      to = d->to;
      transition = d->transition;
    } else if (const auto* d = typed->get<LoopRolled>()) {
      to = d->to;
      transition = d->transition;
    } else if (const auto* d = typed->get<UndoDone>()) {
      to = d->state;
    }
    if (const auto* d = typed->get<RunFinished>(); d && typed->kind == FeedbackKind::Run) to = d->state;
    if (to.empty()) return;
    ReplayStep r;
    r.t = e.t;
    r.step = int(steps.size());
    r.transition = transition;
    r.to_name = to;
    r.to = state_index(program, to);
    steps.push_back(r);
  });
}

}  // namespace

ReplaySession::ReplaySession(const std::string& run_dir, ReplayConfig config) : cfg_(std::move(config)), dir_(run_dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(run_dir)) throw std::runtime_error(run_dir + ": not a directory (a run's output, `ersa run --motion HZ --out DIR`)");
  const fs::path d(run_dir);
  if (!fs::exists(d / "motion.jsonl"))
    throw std::runtime_error((d / "motion.jsonl").string() + ": missing; record the run with `ersa run --motion 25 ...` (a session: `ersa teach|train --motion 25 ...`)");
  auto scenario = task::load_scenario_file((d / "scenario.yaml").string());
  if (!scenario) throw std::runtime_error(scenario.error().message);
  auto program = load_program_file((d / "program.json").string());
  if (!program) throw std::runtime_error(program.error().message);
  program_ = std::move(*program);
  auto motion = cell::read_motion_file((d / "motion.jsonl").string());
  if (!motion) throw std::runtime_error(motion.error().message);
  motion_ = std::move(*motion);
  if (motion_.classes.size() != scenario->object_classes.size())
    throw std::runtime_error((d / "motion.jsonl").string() + ": classes: " + std::to_string(motion_.classes.size()) +
                             " in the header, the run's scenario has " + std::to_string(scenario->object_classes.size()));
  for (std::size_t i = 0; i < motion_.classes.size(); ++i)
    if (motion_.classes[i] != scenario->object_classes[i].name)
      throw std::runtime_error((d / "motion.jsonl").string() + ": classes[" + std::to_string(i) + "]: '" + motion_.classes[i] +
                               "', the run's scenario has '" + scenario->object_classes[i].name + "'");
  if (fs::exists(d / "trace.jsonl") || !fs::exists(d / "feedback.jsonl")) {
    steps_ = read_trace((d / "trace.jsonl").string(), program_);
  } else {
    session_ = true;
    read_feedback((d / "feedback.jsonl").string(), program_, steps_, events_);
  }
  if (session_ && fs::exists(d / "programs.jsonl")) {
    auto versions = read_program_history_file((d / "programs.jsonl").string());
    if (!versions) throw std::runtime_error(versions.error().message);
    versions_ = std::move(*versions);
  }
  if (versions_.empty()) versions_.push_back({0.0, program_});
  version_msgs_.assign(versions_.size(), std::string());
  for (ReplayStep& s : steps_) {
    s.in_final = state_index(program_, s.to_name) >= 0;
    s.to = state_index(versions_[version_at(versions_, s.t)].program, s.to_name);
  }
  auto w = world::World::create(*scenario);
  if (!w) throw std::runtime_error(w.error().message);
  world_ = std::move(*w);
  scene_ = std::make_unique<cell::WorldScene>(*world_);
  data_ = std::make_unique<robot::RobotData>(world_->robot_model());
  scene_msg_ = scene_message(*scene_);
}

const std::string& ReplaySession::program_message(std::size_t i) {
  namespace fs = std::filesystem;
  i = std::min(i, versions_.size() - 1);
  if (!version_msgs_[i].empty()) return version_msgs_[i];
  const Program& p = versions_[i].program;
  std::string dot = program_to_dot(p);
  if (const auto lr = dot.find("rankdir=LR"); lr != std::string::npos) dot.replace(lr, 10, "rankdir=TB");
  std::string svg;
  if (cfg_.diagram_svg) {
    const fs::path tmp = fs::temp_directory_path() / ("ersa-replay-" + std::to_string(::getpid()) + ".dot");
    svg = dot_to_svg(dot, tmp.string());
    std::error_code ec;
    fs::remove(tmp, ec);
  }
  page::ProgramDiagram m;
  m.states = int(p.states().size());
  m.transitions = int(p.transitions().size());
  m.current = p.valid_state(p.initial_state()) ? p.states()[std::size_t(p.initial_state())].name : std::string();
  m.svg = std::move(svg);
  m.version = i;
  m.versions = versions_.size();
  m.version_t = round4(versions_[i].t);
  version_msgs_[i] = page::to_text(m);
  return version_msgs_[i];
}

ReplaySession::~ReplaySession() = default;

int ReplaySession::step_at(double t) const {
  auto it = std::upper_bound(steps_.begin(), steps_.end(), t, [](double x, const ReplayStep& s) { return x < s.t; });
  return int(it - steps_.begin()) - 1;
}

std::string ReplaySession::state_name_at(double t, int* index) const {
  const int k = step_at(t);
  const Program& drawn = versions_[version_at(versions_, t)].program;
  const int i = k < 0 ? drawn.initial_state() : steps_[std::size_t(k)].to;
  if (index) *index = i;
  if (k >= 0) return steps_[std::size_t(k)].to_name;
  return drawn.valid_state(i) ? drawn.states()[std::size_t(i)].name : std::string("start");
}

template <class M>
void ReplaySession::send(int client, const M& message) {
  outbox_.push_back({client, page::to_text(message), false});
}

void ReplaySession::drop(int client, const std::string& why) {
  log_.push_back("client " + std::to_string(client) + ": dropped message: " + why);
  send(client, page::Dropped{why});
}

int ReplaySession::connect() {
  const int id = next_client_++;
  last_seq_[id] = 0;
  page::ReplayInfo info;
  info.dir = std::filesystem::path(dir_).filename().string();
  info.duration = round4(duration());
  info.rate_hz = motion_.rate_hz;
  info.kind = session_ ? page::RecordingKind::Session : page::RecordingKind::Run;
  for (const auto& s : steps_) info.steps.push_back({round4(s.t), s.to_name});
  for (const auto& v : versions_) info.versions.push_back(round4(v.t));
  for (const auto& e : events_) info.events.push_back({round4(e.t), e.kind, e.message});
  page::Hello hello;
  hello.client = id;
  hello.role = page::PageRole::Viewer;
  hello.scenario = world_->cell().name;
  hello.dt = cfg_.dt;
  hello.replay = std::move(info);
  send(id, hello);
  outbox_.push_back({id, scene_msg_, false});
  shown_version_ = version_at(versions_, pos_);
  outbox_.push_back({id, program_message(shown_version_), false});
  force_publish_ = true;
  wrist_pos_ = -1.0;  // the new page gets the wrist image too
  return id;
}

void ReplaySession::disconnect(int client) { last_seq_.erase(client); }

void ReplaySession::receive(int client, std::string_view text) {
  auto it = last_seq_.find(client);
  if (it == last_seq_.end()) return;
  Parsed p = parse_client_message(text, it->second, cfg_.protocol);
  if (!p.message) return drop(client, p.drop_reason);
  const ClientMessage& m = *p.message;
  applied_seq_ = m.seq;
  if (const auto* s = std::get_if<Seek>(&m.payload)) {
    pos_ = std::clamp(s->t, 0.0, duration());
    force_publish_ = true;
  } else if (const auto* pl = std::get_if<Play>(&m.payload)) {
    playing_ = pl->playing;
    speed_ = pl->speed;
    if (playing_ && pos_ >= duration()) pos_ = 0.0;  // play at the end starts again
    force_publish_ = true;
  } else if (const auto* pg = std::get_if<Ping>(&m.payload)) {
    send(client, page::Pong{pg->client_time, pos_});
  } else {
    drop(client, std::string(type_name(m.payload)) + ": a replay is only watched (seek, play, pause)");
  }
}

void ReplaySession::step() {
  clock_ += cfg_.dt;
  if (!playing_) return;
  pos_ += cfg_.dt * speed_;
  if (pos_ >= duration()) {
    pos_ = duration();
    playing_ = false;
    force_publish_ = true;
  }
}

std::string ReplaySession::state_message() {
  const cell::MotionFrame& f = motion_.at(pos_);
  scene_->update(*world_, f);
  const Eigen::Vector3d tcp = world_->X_world_base() * robot::X_base_tcp(world_->robot_model(), *data_, f.q).translation();
  const int k = step_at(pos_);
  page::State m;
  m.t = round4(pos_);
  m.seq = applied_seq_;
  m.tcp = m.grip = m.target = {round4(tcp.x()), round4(tcp.y()), round4(tcp.z())};
  for (int i = 0; i < 7; ++i) m.q[i] = round4(f.q[i]);
  m.d = page::drawables_of(*scene_);
  page::ReplayPosition& r = m.replay.emplace();
  r.t = round4(pos_);
  r.frame_t = round4(f.t);
  r.duration = round4(duration());
  r.playing = playing_;
  r.speed = speed_;
  r.state = state_name_at(pos_, &r.state_index);
  r.undone_later = k >= 0 && !steps_[std::size_t(k)].in_final;
  r.version = version_at(versions_, pos_);
  r.step = k;
  r.transition = k >= 0 ? steps_[std::size_t(k)].transition : -1;
  ++state_messages_;
  return page::to_text(m);
}

void ReplaySession::publish_due(bool) {
  if (last_seq_.empty()) return;
  const bool moved = pos_ != published_pos_;
  if (!force_publish_ && !(moved && clock_ - last_state_clock_ >= 1.0 / cfg_.state_rate_hz - 1e-9)) return;
  const bool force_publish_was = force_publish_;
  force_publish_ = false;
  last_state_clock_ = clock_;
  published_pos_ = pos_;
  const bool forced = force_publish_was;
  // The diagram first, so the state is highlighted in the program as it was then.
  if (const std::size_t v = version_at(versions_, pos_); v != shown_version_) {
    shown_version_ = v;
    outbox_.push_back({-1, program_message(v), false});
  }
  outbox_.push_back({-1, state_message(), false});  // also puts the scene at the frame
  // The wrist image: at a seek (or a new page) at once, while playing at most wrist_rate_hz.
  if (cfg_.render_wrist && pos_ != wrist_pos_ && (forced || clock_ - last_wrist_clock_ >= 1.0 / cfg_.wrist_rate_hz - 1e-9)) {
    last_wrist_clock_ = clock_;
    wrist_pos_ = pos_;
    publish_wrist();
  }
}

void ReplaySession::publish_wrist() {
  try {
    if (!wrist_) wrist_ = std::make_unique<WristImage>(cfg_.wrist_width, cfg_.wrist_height);
    outbox_.push_back({-1, wrist_->jpeg(*world_, *scene_, 0), true});
    ++wrist_images_;
  } catch (const std::exception& e) {
    log_.push_back(std::string("wrist camera off: ") + e.what());
    cfg_.render_wrist = false;
  }
}

std::vector<Outgoing> ReplaySession::take_outbox() {
  std::vector<Outgoing> out;
  out.swap(outbox_);
  return out;
}

}  // namespace ersa::train
