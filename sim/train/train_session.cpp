#include "train/train_session.hpp"

#include "operator/live_port.hpp"

#include "train/page_messages.hpp"
#include "train/hint_words.hpp"

#include "cell/motion_recorder.hpp"

#include "operator/diagnosis.hpp"
#include "operator/plan_places.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cell/cell_perception.hpp"
#include "cell/world_scene.hpp"
#include "ersa/dot.hpp"
#include "ersa/program_json.hpp"
#include "ersa/session_log.hpp"
#include "operator/guiding_driver.hpp"
#include "operator/programming_session.hpp"
#include "task/task_run.hpp"
#include "world/cell_robot_port.hpp"
#include "world/world.hpp"

namespace ersa::train {

using nlohmann::json;

op::HandConfig mouse_hand_config() {
  op::HandConfig h;
  h.max_force = 60.0;
  h.max_torque = 15.0;
  return h;
}

namespace {

std::array<double, 3> vec(const Eigen::Vector3d& v, double scale = 1e4) {
  return {std::round(v.x() * scale) / scale, std::round(v.y() * scale) / scale, std::round(v.z() * scale) / scale};
}
double r4(double v) { return round4(v); }

}  // namespace

template <class M>
void TrainSession::send(int client, const M& message) {
  outbox_.push_back({client, page::to_text(message), false});
}

TrainSession::TrainSession(const task::Scenario& scenario, TrainConfig config, const op::Plan* plan,
                           const Tutorial* tutorial)
    : scenario_(scenario), cfg_(std::move(config)), plan_(plan), tutorial_(tutorial), hand_(cfg_.hand),
      // While the robot moves by itself (restore, gripper, RUN) the page's hand lets go
      // (op::LivePort, as the virtual operator's).
      cell_(scenario_, cfg_.settings, cfg_.seed,
            [this](op::LivePort::Motion, bool moving) {
              in_blocking_ = moving;
              if (moving) cell_.perception->clear_robot_pose();  // the arm leaves the last sample's pose
              if (moving && grabbed_) {
                grabbed_ = false;
                send(hand_client_, page::Released{"the robot moves by itself"});
              }
              hand_.release();
              if (!moving) target_ = target_prev_ = op::target_at(cell_.world->X_world_tcp());
            }),
      tutorial_progress_(tutorial) {
  cell_.port->set_step_observer([this](const world::World&) {
    if (blocking_hook_) blocking_hook_();
  });
  if (tutorial_ && !cfg_.settings.session.interface.is_default()) {
    own_tutorial_ = for_interface(*tutorial_, cfg_.settings.session.interface);
    tutorial_ = &*own_tutorial_;
  }
  steps_per_sample_ = std::max(1, static_cast<int>(std::lround(1.0 / (cfg_.sample_rate_hz * cell_.world->dt()))));
  scene_ = std::make_unique<cell::WorldScene>(*cell_.world);

  if (!cfg_.out_dir.empty()) {
    writer_ = op::open_session_log(cfg_.out_dir, cfg_.sample_rate_hz, cfg_.scenario_name, cfg_.seed, "trainee");
    feedback_out_.open(cfg_.out_dir + "/feedback.jsonl", std::ios::trunc);
    if (!feedback_out_) throw std::runtime_error(cfg_.out_dir + "/feedback.jsonl: cannot open");
    versions_out_.open(cfg_.out_dir + "/programs.jsonl", std::ios::trunc);
    if (!versions_out_) throw std::runtime_error(cfg_.out_dir + "/programs.jsonl: cannot open");
    if (cfg_.motion_rate_hz > 0) {
      motion_ = std::make_unique<cell::MotionRecorder>(cfg_.out_dir + "/motion.jsonl", *cell_.world, cfg_.motion_rate_hz);
      cell_.world->set_step_observer([this](const world::World& w) { motion_->sample(w); });
    }
  }
  // The arm starts at the plan's home, gripper down, resting in guiding mode.
  const Eigen::Vector3d home = plan_ ? op::resolve_place(plan_->home_place, scenario_) : cfg_.home;
  if (auto q = op::guiding_posture(cell_.world->robot_model(), cell_.world->X_world_base(), home, cfg_.home_yaw)) cell_.world->reset_arm(*q);
  cell_.world->arm_guiding();
  target_ = target_prev_ = op::target_at(cell_.world->X_world_tcp());
  write_outputs();  // teach.json exists from the start
}

TrainSession::~TrainSession() = default;

double TrainSession::time() const { return cell_.world->time(); }
double TrainSession::dt() const { return cell_.world->dt(); }
const std::vector<ersa::FeedbackEvent>& TrainSession::feedback() const { return cell_.session->feedback(); }

int TrainSession::connect() {
  const int id = next_client_++;
  last_seq_[id] = 0;
  if (hand_client_ < 0) hand_client_ = id;
  page::Hello hello;
  hello.client = id;
  hello.role = is_hand(id) ? page::PageRole::Hand : page::PageRole::Viewer;
  hello.scenario = scenario_.name;
  hello.dt = cell_.world->dt();
  // The keypad and the gesture reminders follow the interface (system.interface).
  const ersa::Interface& in = cfg_.settings.session.interface;
  for (const std::string& b : session::known_buttons())
    if (const auto k = ersa::command_kind_from_button(b); k && in.by_button(*k)) hello.buttons.push_back(b);
  for (const ersa::InterfaceCommand& c : ersa::kInterfaceCommands)
    if (const auto g = in.gesture_for(c.command))
      hello.gestures.push_back({std::string(ersa::to_string(*g)), std::string(ersa::to_string(c.command)), ersa::spoken_gesture(*g),
                                std::string(ersa::button_name(c.command))});
  hello.tutorial = tutorial_state();
  send(id, hello);
  outbox_.push_back({id, scene_message(), false});
  program_changed();  // the diagram so far, to everyone
  return id;
}

int TrainSession::connect_viewer() {
  view_only_.insert(next_client_);
  if (hand_client_ < 0) hand_client_ = 0;  // keeps connect() from giving this one the hand
  const int id = connect();
  if (hand_client_ == 0) hand_client_ = -1;
  return id;
}

void TrainSession::disconnect(int client) {
  last_seq_.erase(client);
  view_only_.erase(client);
  if (client != hand_client_) return;
  if (grabbed_) {
    hand_.release();
    grabbed_ = false;
  }
  hand_client_ = -1;
  for (const auto& [c, seq] : last_seq_)
    if (!view_only_.count(c)) {
      hand_client_ = c;
      break;
    }
  if (hand_client_ > 0) send(hand_client_, page::Role{page::PageRole::Hand});
}

void TrainSession::researcher_hint(const std::string& kind, const std::string& answer) {
  ++hints_;
  ++hints_by_kind_[kind];
  if (writer_) {
    session::Event ev;
    ev.t = std::max(cell_.world->time(), last_event_t_);
    last_event_t_ = ev.t;
    ev.kind = "hint";
    ev.data = {{"answer", answer}, {"diagnosis", kind}, {"by", "researcher"}};
    writer_->write(ev);
  }
  send(-1, page::Hint{hints_, kind, answer});
  write_outputs();
}

std::pair<std::string, std::string> TrainSession::suggested_hint() const {
  const Hint h = hint();
  return {h.kind, h.answer};
}

json TrainSession::score() {
  if (!score_fn_) return nullptr;
  send(-1, page::Scoring{});
  if (blocking_hook_) blocking_hook_();
  grabbed_ = false;
  hand_.release();
  last_result_ = score_fn_(cell_.session->started() ? cell_.session->programmer().program() : ersa::Program{}, hints_, undos_);
  send(-1, page::Score{last_result_});
  write_outputs();
  return last_result_;
}

void TrainSession::drop(int client, const std::string& why) {
  ++dropped_;
  log_.push_back("client " + std::to_string(client) + ": dropped message: " + why);
  send(client, page::Dropped{why});
}

void TrainSession::receive(int client, std::string_view text) {
  auto it = last_seq_.find(client);
  if (it == last_seq_.end()) return;  // not connected
  Parsed p = parse_client_message(text, it->second, cfg_.protocol);
  if (!p.message) return drop(client, p.drop_reason);
  const auto& m = *p.message;
  // Only the hand guides and presses; a viewer may ping.
  if (!is_hand(client) && !std::holds_alternative<Ping>(m.payload))
    return drop(client, std::string("viewer may not send '") + std::string(type_name(m.payload)) + "' (another page has the hand)");
  handle(client, m);
}

void TrainSession::handle(int client, const ClientMessage& m) {
  applied_seq_ = m.seq;
  if (const auto* g = std::get_if<Grab>(&m.payload)) {
    const Eigen::Vector3d tcp = cell_.world->X_world_tcp().translation();
    const Eigen::Vector3d pt(g->point[0], g->point[1], g->point[2]);
    if ((pt - tcp).norm() > cfg_.grab_radius_m) return drop(client, "grab: the point is not on the gripper");
    grabbed_ = true;
    hand_.release();
    target_ = op::target_at(cell_.world->X_world_tcp());
    target_prev_ = target_;
    grab_tcp_ = target_.p_world_tcp;
    grab_yaw_ = target_.yaw;
    offset_.setZero();
    twist_ = 0;
    tilt_ = 0;
    if (tutorial_progress_.on_event("grab") && tutorial_) send(-1, page::Tutorial{*tutorial_state()});
  } else if (const auto* d = std::get_if<Drag>(&m.payload)) {
    if (!grabbed_) return drop(client, "drag without a grab");
    offset_ = Eigen::Vector3d(d->offset[0], d->offset[1], d->offset[2]);
    twist_ = d->twist;
    tilt_ = d->tilt;
  } else if (std::holds_alternative<Release>(m.payload)) {
    grabbed_ = false;
    hand_.release();
  } else if (const auto* b = std::get_if<Button>(&m.payload)) {
    press(b->command);
  } else if (std::holds_alternative<HintRequest>(m.payload)) {
    ++hints_;
    const Hint h = hint();
    ++hints_by_kind_[h.kind];
    if (writer_) {
      session::Event ev;
      ev.t = std::max(cell_.world->time(), last_event_t_);
      last_event_t_ = ev.t;
      ev.kind = "hint";
      ev.data = {{"answer", h.answer}, {"diagnosis", h.kind}};  // "kind" is the event's own key
      writer_->write(ev);
    }
    send(-1, page::Hint{hints_, h.kind, h.answer});
    write_outputs();
  } else if (const auto* a = std::get_if<TutorialAction>(&m.payload)) {
    if (a->action == "start") tutorial_progress_.start();
    else if (a->action == "skip") tutorial_progress_.skip();
    else tutorial_progress_.stop();
    if (tutorial_) send(-1, page::Tutorial{*tutorial_state()});
  } else if (std::holds_alternative<ScoreRequest>(m.payload)) {
    if (!score_fn_) return drop(client, "score: this server has no test schedule");
    send(-1, page::Scoring{});
    // The score runs a whole test schedule and blocks the loop: the pages get "scoring" now
    // (the blocking hook sends the outbox), not together with the score.
    if (blocking_hook_) blocking_hook_();
    grabbed_ = false;
    hand_.release();
    last_result_ = score_fn_(cell_.session->started() ? cell_.session->programmer().program() : ersa::Program{}, hints_, undos_);
    send(-1, page::Score{last_result_});
    write_outputs();
  } else if (const auto* p = std::get_if<Ping>(&m.payload)) {
    send(client, page::Pong{p->client_time, cell_.world->time()});
  } else if (std::holds_alternative<Seek>(m.payload) || std::holds_alternative<Play>(m.payload)) {
    drop(client, std::string(type_name(m.payload)) + ": only a replay plays back (ersa train --replay DIR)");
  }
}

void TrainSession::press(ersa::CommandKind command) {
  if (!cell_.session->started()) on_sample();  // the programmer starts at the first sample
  const double t = cell_.world->time();
  if (writer_) writer_->write(session::ButtonPress{t, std::string(ersa::button_name(command))});
  ++buttons_;
  if (command == ersa::CommandKind::Undo) ++undos_;
  if (command == ersa::CommandKind::Run) ++runs_;
  // A person takes the hand off the gripper to press a button.
  grabbed_ = false;
  hand_.release();
  for (auto& e : cell_.session->on_button(command, t)) heard(e);
  cell_.world->arm_guiding();
  target_ = target_prev_ = op::target_at(cell_.world->X_world_tcp());
  write_outputs();
}

void TrainSession::step() {
  if (grabbed_) {
    op::HandTarget raw;
    raw.p_world_tcp = grab_tcp_ + offset_;
    raw.yaw = grab_yaw_;
    raw.twist = twist_;
    raw.tilt = tilt_;
    // The mouse target arrives in jumps: a first-order low-pass makes the hand's feed-forward
    // velocity finite; the reach limit (with the force cap) keeps a wild drag from yanking the arm.
    const double a = cell_.world->dt() / (cfg_.target_tau_s + cell_.world->dt());
    target_prev_ = target_;
    target_.p_world_tcp += a * (raw.p_world_tcp - target_.p_world_tcp);
    target_.yaw = raw.yaw;
    target_.twist += a * (raw.twist - target_.twist);
    // The nod tilts towards the gripper's heading; no tilt term at all until the page nods.
    if (raw.tilt != 0.0 || target_.tilt != 0.0) {
      target_.tilt += a * (raw.tilt - target_.tilt);
      target_.tilt_heading = grab_yaw_;
      if (raw.tilt == 0.0 && std::abs(target_.tilt) < 1e-4) target_.tilt = 0.0;
    }
    const Eigen::Vector3d tcp = cell_.world->X_world_tcp().translation();
    const Eigen::Vector3d d = target_.p_world_tcp - tcp;
    if (d.norm() > cfg_.max_reach_m) target_.p_world_tcp = tcp + d * (cfg_.max_reach_m / d.norm());
    hand_.apply(*cell_.world, target_, target_prev_);
  }
  cell_.world->step();
  if (++step_counter_ % steps_per_sample_ == 0) on_sample();
}

void TrainSession::on_sample() {
  session::Sample s;
  s.t = cell_.world->time();
  for (int i = 0; i < 7; ++i) s.q[i] = cell_.world->q()[i];
  s.gripper = cell_.world->gripper_reading();
  if (writer_) writer_->write(s);
  // The programmer's robot pose, and the camera's with it, is this sample's (as in a replay of the log).
  cell_.perception->set_robot_pose(cell_.world->q(), cell_.world->gripper_reading());
  for (auto& e : cell_.session->on_sample(s)) heard(e);
}

void TrainSession::heard(const ersa::FeedbackEvent& e) {
  if (e.kind == ersa::FeedbackKind::Applied) {
    if (e.command() == ersa::CommandKind::Undo) {
      if (!applied_steps_.empty()) applied_steps_.pop_back();
    } else if (e.command() != ersa::CommandKind::Variable) {
      ++commands_applied_;
      applied_steps_.push_back(commands_applied_);
    }
  }
  if (const auto* g = e.get<ersa::GestureHeard>(); g && g->verdict == ersa::SegmentVerdict::Gesture) ++gestures_recognized_;
  if (writer_) {
    session::Event ev;
    ev.t = std::max(cell_.world->time(), last_event_t_);
    last_event_t_ = ev.t;
    ev.kind = "feedback";
    ev.data = {{"feedback", std::string(to_string(e.kind))}, {"code", e.code}, {"message", e.message}};
    writer_->write(ev);
  }
  if (feedback_out_.is_open()) feedback_out_ << ersa::to_json(e).dump() << "\n" << std::flush;
  log_.push_back(std::string(to_string(e.kind)) + " " + e.code + ": " + e.message);
  send(-1, page::Feedback{page::feedback_event_view(ersa::to_json(e))});
  if (tutorial_progress_.on_feedback(e) && tutorial_) send(-1, page::Tutorial{*tutorial_state()});
  if (e.kind == ersa::FeedbackKind::Applied || e.kind == ersa::FeedbackKind::Run) program_changed();
}

void TrainSession::program_changed() {
  if (!cell_.session->started()) {
    send(-1, page::ProgramDiagram{});
    return;
  }
  const ersa::Program& p = cell_.session->programmer().program();
  const int cur = cell_.session->programmer().current_state();
  std::string dot = ersa::program_to_dot(p);
  if (!cfg_.out_dir.empty()) {
    (void)ersa::save_program_file(p, cfg_.out_dir + "/program.json");
    std::ofstream(cfg_.out_dir + "/program.dot") << dot;
    const auto& versions = cell_.session->program_versions();
    for (; versions_written_ < versions.size(); ++versions_written_)
      versions_out_ << ersa::program_version_line(versions[versions_written_]) << "\n";
    versions_out_.flush();
    write_outputs();
  }
  // The page's diagram: top to bottom (it fits the side panel; a long program scrolls) with the
  // current state highlighted.
  if (const auto lr = dot.find("rankdir=LR"); lr != std::string::npos) dot.replace(lr, 10, "rankdir=TB");
  const auto close = dot.rfind('}');
  if (close != std::string::npos && cur >= 0)
    dot.insert(close, "  s" + std::to_string(cur) + " [style=filled, fillcolor=\"#ffd54f\"];\n");
  std::string svg;
  if (cfg_.diagram_svg) {
    const std::string tmp = (cfg_.out_dir.empty() ? std::filesystem::temp_directory_path().string() : cfg_.out_dir) + "/.live.dot";
    svg = dot_to_svg(dot, tmp);
  }
  const auto& spec = cell_.session->programmer().spec();
  page::ProgramDiagram diagram;
  diagram.states = int(p.states().size());
  diagram.transitions = int(p.transitions().size());
  diagram.current = cur >= 0 && cur < int(spec.states.size()) ? spec.states[cur].name : "";
  diagram.svg = std::move(svg);
  send(-1, diagram);
}

TrainSession::Hint TrainSession::hint() const {
  if (!plan_) return {"none", "Ask the trainer: no teaching plan for this scenario."};
  // The simulated researcher's answer (operator/diagnosis.hpp), the same as the virtual
  // participants get: the program taught so far against the task, not the commands pressed.
  op::Diagnosis d;
  if (cell_.session->started()) {
    const auto& pr = cell_.session->programmer();
    d = op::diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), *plan_);
  } else {  // nothing taught yet: the program is its initial state
    ersa::ProgramSpec spec;
    spec.states.emplace_back();
    spec.states.back().name = "start";
    d = op::diagnose(ersa::Program(std::move(spec)), 0, false, *plan_);
  }
  // In the cell's words and the page's state names (train/hint_words.hpp).
  HintContext now;
  if (cell_.session->started()) {
    const auto& pr = cell_.session->programmer();
    const auto& states = pr.spec().states;
    const StateId q = pr.current_state();
    now.current_state = q >= 0 && q < StateId(states.size()) ? states[q].name : "";
    now.branch_pending = cell_.session->programmer().pending().has_value();
  } else {
    now.current_state = "start";
  }
  return {op::to_string(d.kind), hint_answer(d, *plan_, scenario_, now)};
}

std::optional<page::TutorialState> TrainSession::tutorial_state() const {
  if (!tutorial_) return std::nullopt;
  page::TutorialState t;
  t.title = tutorial_->title;
  t.active = tutorial_progress_.active();
  t.step = tutorial_progress_.step();
  t.passed = tutorial_progress_.passed();
  t.finished = tutorial_progress_.finished();
  for (const auto& s : tutorial_->steps) t.steps.push_back({s.id, s.title, s.text});
  return t;
}

std::string TrainSession::scene_message() const { return train::scene_message(*scene_); }

std::string TrainSession::state_message(bool behind) {
  scene_->update(*cell_.world);
  const Eigen::Isometry3d X = cell_.world->X_world_tcp();
  page::State m;
  m.t = r4(cell_.world->time());
  m.seq = applied_seq_;
  m.tcp = vec(X.translation());
  m.grip = vec(X * cfg_.hand.p_tcp_grip);
  for (int i = 0; i < 7; ++i) m.q[i] = r4(cell_.world->q()[i]);
  m.grabbed = grabbed_;
  m.force = vec(hand_.last_force(), 10);
  m.target = vec(target_.p_world_tcp);
  m.behind = behind;
  m.running = in_blocking_;
  m.d = page::drawables_of(*scene_);
  ++state_messages_;
  return page::to_text(m);
}

void TrainSession::publish_due(bool behind) {
  const double t = cell_.world->time();
  if (t - last_state_t_ >= 1.0 / cfg_.state_rate_hz - 1e-9) {
    last_state_t_ = t;
    outbox_.push_back({-1, state_message(behind), false});
  }
  if (cfg_.render_wrist && t - last_wrist_t_ >= 1.0 / cfg_.wrist_rate_hz - 1e-9) {
    last_wrist_t_ = t;
    publish_wrist();
  }
}

void TrainSession::publish_wrist() {
  try {
    if (!wrist_) wrist_ = std::make_unique<WristImage>(cfg_.wrist_width, cfg_.wrist_height);
    scene_->update(*cell_.world);
    outbox_.push_back({-1, wrist_->jpeg(*cell_.world, *scene_, cfg_.seed), true});
  } catch (const std::exception& e) {
    log_.push_back(std::string("wrist camera off: ") + e.what());
    cfg_.render_wrist = false;
  }
}

std::vector<Outgoing> TrainSession::take_outbox() {
  std::vector<Outgoing> out;
  out.swap(outbox_);
  return out;
}

json TrainSession::teach_json() const {
  json j;
  j["source"] = "trainee";
  j["teach_time_s"] = cell_.world->time();
  j["hints"] = hints_;
  j["hints_by_kind"] = hints_by_kind_;
  j["undos"] = undos_;
  j["buttons"] = buttons_;
  j["runs"] = runs_;
  j["commands_applied"] = commands_applied_;
  j["gestures_recognized"] = gestures_recognized_;
  j["messages_dropped"] = dropped_;
  j["seed"] = cfg_.seed;
  j["tutorial"] = {{"passed", tutorial_progress_.passed()}, {"finished", tutorial_progress_.finished()}};
  if (cell_.session->started()) {
    j["states"] = cell_.session->programmer().program().states().size();
    j["transitions"] = cell_.session->programmer().program().transitions().size();
  }
  return j;
}

void TrainSession::write_outputs() {
  if (cfg_.out_dir.empty()) return;
  auto atomic = [](const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream f(tmp, std::ios::trunc);
      f << text;
      if (!f) return;
    }
    std::filesystem::rename(tmp, path);
  };
  atomic(cfg_.out_dir + "/teach.json", teach_json().dump(2) + "\n");
  if (!last_result_.is_null()) atomic(cfg_.out_dir + "/result.json", last_result_.dump(2) + "\n");
}

void TrainSession::finish() {
  for (auto& e : cell_.session->finish()) heard(e);
  program_changed();
  write_outputs();
  if (motion_) {
    cell_.world->set_step_observer({});
    if (!motion_->close()) log_.push_back(motion_->error());
  }
}

}  // namespace ersa::train
