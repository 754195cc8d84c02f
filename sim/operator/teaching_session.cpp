// The teaching session's streams (samples, feedback, annotations, keyframes), the hand (paths,
// guiding, gestures, buttons) and the cell as the participant sees it (teaching_session.hpp).
#include "operator/teaching_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "ersa/stage_clock.hpp"
#include "render/frame_io.hpp"
#include "robot/inverse_kinematics.hpp"

namespace ersa::op {

TeachingSession::TeachingSession(const task::Scenario& scenario, const Plan& plan, const Profile& profile, const TeachOptions& opt)
    : plan_(plan), prof_(profile), opt_(opt), rng_(opt.seed), err_rng_(opt.seed ^ 0x5bd1e995ULL), ask_rng_(opt.seed ^ 0x9e3779b97f4a7c15ULL),
      cell_(teaching_scenario(scenario, plan), opt.settings, opt.seed, [this](LivePort::Motion m, bool starting) {
        if (m == LivePort::Motion::Move && starting) hand_.release();  // the robot moves by itself: the hand lets go
      }) {
  gesture_limits_ = gesture_limits(opt.settings.session.recognizer);
  driver_ = std::make_unique<GuidingDriver>(*cell_.world, hand_, 1.0 / opt.sample_rate_hz);
  if (!opt.out_dir.empty()) {
    writer_ = open_session_log(opt.out_dir, opt.sample_rate_hz, opt.scenario_name, opt.seed, "simulated", {{"profile", prof_.name}});
    if (opt.keyframes) std::filesystem::create_directories(opt.out_dir + "/keyframes");
    if (opt.motion_rate_hz > 0) {
      motion_ = std::make_unique<cell::MotionRecorder>(opt.out_dir + "/motion.jsonl", *cell_.world, opt.motion_rate_hz);
      cell_.world->set_step_observer([this](const world::World& w) { motion_->sample(w); });
    }
  }
  labels_["start"] = "start";
  places_["start"] = resolve_place(plan.home_place, cell_.task->scenario());
}

TeachResult TeachingSession::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  start_at_home();
  const bool ok = teach_from(0, 0, false);
  stats_.finished = ok;
  if (ok && prof_.recovery.test_run_after_teaching) test_and_repair();
  if (stats_.outcome == "completed" && !stats_.finished) stats_.outcome = "gave_up";
  hands_off(0.5);
  cell_.session->finish();
  stats_.teach_time_s = cell_.world->time();
  if (motion_) {
    cell_.world->set_step_observer({});
    if (!motion_->close()) throw std::runtime_error(motion_->error());
  }
  TeachResult r;
  r.program = cell_.session->programmer().program();
  r.feedback = cell_.session->feedback();
  r.program_versions = cell_.session->program_versions();
  r.stats = stats_;
  r.physics_faults = cell_.world->fault_report();
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return r;
}

void TeachingSession::on_sample(const world::World& w) {
  session::Sample s;
  s.t = w.time();
  for (int i = 0; i < 7; ++i) s.q[i] = w.q()[i];
  s.gripper = w.gripper_reading();
  if (writer_) {
    stage::Scope logging(stage::Stage::Logging);
    writer_->write(s);
  }
  for (auto& e : cell_.session->on_sample(s)) heard(e);
}

void TeachingSession::heard(const FeedbackEvent& e) {
  const bool taught = e.kind == FeedbackKind::Applied && e.command() != CommandKind::Undo;
  if (taught) ++stats_.commands_applied;
  if (writer_) {
    session::Event ev;
    ev.t = std::max(cell_.world->time(), last_event_t_);
    last_event_t_ = ev.t;
    ev.kind = "feedback";
    ev.data = {{"feedback", std::string(to_string(e.kind))}, {"code", e.code}, {"message", e.message}};
    writer_->write(ev);
  }
  if (taught && e.command() != CommandKind::Branch && e.command() != CommandKind::Variable) keyframe(e.code);
  inbox_.push_back(e);
}

void TeachingSession::annotate(double t0, double t1, const std::string& intent, nlohmann::json data) {
  if (!writer_) return;
  session::Annotation a;
  a.t_start = t0;
  a.t_end = std::max(t0, t1);
  a.intent = intent;
  a.data = std::move(data);
  writer_->write(a);
}

void TeachingSession::keyframe(const std::string& code) {
  if (!writer_ || !opt_.keyframes) return;
  try {
    if (!study_) {
      renderer_ = std::make_shared<render::Renderer>();
      scene_ = std::make_unique<cell::WorldScene>(*cell_.world);
      auto cams = cell::cell_cameras(cell_.world->cell(), cell_.world->robot_model());
      const auto* c = cell::find_camera(cams, "study");
      if (!c) return;
      study_ = std::make_unique<cell::CellCamera>(*c);
    }
    cell::CameraFrame frame;
    {
      stage::Scope render(stage::Stage::Render);
      scene_->update(*cell_.world);
      cell::render_camera(*renderer_, *scene_, *study_, false, opt_.seed, frame);
    }
    char name[64];
    std::snprintf(name, sizeof name, "/keyframes/%03d_%s.png", stats_.keyframes, code.c_str());
    stage::Scope logging(stage::Stage::Logging);
    render::write_png(opt_.out_dir + name, frame.colour);
    ++stats_.keyframes;
  } catch (const std::exception& e) {
    if (stats_.keyframes == 0) stats_.notes.push_back(std::string("keyframes off: ") + e.what());
    opt_.keyframes = false;
  }
}

HandPath TeachingSession::new_path() {
  HandTarget h = target_at(cell_.world->X_world_tcp());
  h.yaw = yaw_;
  TremorConfig tr;
  tr.rms_m = rng_.uniform(0.1e-3, 0.3e-3);
  return HandPath(h, cell_.world->time(), tr, rng_.next());
}

void TeachingSession::run(const HandPath& path) {
  cell_.world->arm_guiding();
  driver_->run_until(path.end_time(), &path, [this](const world::World& w) { on_sample(w); });
}

void TeachingSession::hands_off(double seconds) {
  cell_.world->arm_guiding();
  hand_.release();
  driver_->run_until(cell_.world->time() + seconds, nullptr, [this](const world::World& w) { on_sample(w); });
}

void TeachingSession::guide_to(const Eigen::Vector3d& p_goal, double yaw) {
  HandPath path = new_path();
  path.hold(rng_.uniform(prof_.speed.think[0], prof_.speed.think[1]));
  const Eigen::Vector3d p = p_goal + Eigen::Vector3d(rng_.normal(0, prof_.precision.position_sd_m), rng_.normal(0, prof_.precision.position_sd_m),
                                                     rng_.normal(0, 0.5 * prof_.precision.position_sd_m));
  const Eigen::Vector3d p0 = path.end_target().p_world_tcp;
  const double speed = rng_.uniform(prof_.speed.reach_peak_speed[0], prof_.speed.reach_peak_speed[1]);
  if ((p - p0).norm() > 0.1 && rng_.chance(prof_.speed.hesitation_probability)) {
    const Eigen::Vector3d mid = p0 + rng_.uniform(0.4, 0.7) * (p - p0);
    path.reach(mid, yaw, HandPath::reach_duration((mid - p0).norm(), speed));
    path.hold(rng_.uniform(0.2, 0.8));  // hesitation
  }
  // A high point first when going low (people lift over things), as a human would approach.
  path.reach(p, yaw, HandPath::reach_duration((p - path.end_target().p_world_tcp).norm(), speed));
  path.hold(pause());
  yaw_ = yaw;
  run(path);
}

void TeachingSession::guide_back_to(const Eigen::Vector3d& p_goal, double yaw) {
  const double z_safe = highest_rim() + 0.15;
  const Eigen::Vector3d p0 = cell_.world->X_world_tcp().translation();
  if (p0.z() < z_safe && std::hypot(p_goal.x() - p0.x(), p_goal.y() - p0.y()) > 0.05) {
    guide_to(Eigen::Vector3d(p0.x(), p0.y(), z_safe), yaw_);
    guide_to(Eigen::Vector3d(p_goal.x(), p_goal.y(), std::max(z_safe, p_goal.z())), yaw);
  }
  guide_to(p_goal, yaw);
}

void TeachingSession::gesture(GestureKind kind, const Eigen::Vector3d& circle_center, bool botch, const std::string& label, bool confuse) {
  HandPath path = new_path();
  // A gesture in place of a button often follows a command that moved the robot by itself (a
  // restore, then GRIPPER): the participant waits until the arm is still in the hand first, as the
  // recognizer needs a standstill before a gesture (a button needs none).
  if (is_interface_gesture(kind)) path.hold(pause());
  PerformedGesture g = append_gesture(path, kind, prof_.gestures, rng_, circle_center, botch, gesture_limits_, confuse);
  path.hold(pause());
  run(path);
  ++stats_.gestures_performed;
  nlohmann::json data = {{"label", label}, {"botched", botch}, {"amplitude", g.amplitude}, {"duration", g.duration}};
  if (botch && confuse) data["confused_with"] = std::string(to_string(look_alike(kind)));
  annotate(g.t_start, g.t_end, std::string(to_string(kind)), std::move(data));
}

std::optional<GestureKind> TeachingSession::gesture_for(Action a) const {
  if (auto g = gesture_of(a)) return g;
  const std::optional<CommandKind> c = command_of(a);
  return c ? opt_.settings.session.interface.gesture_for(*c) : std::nullopt;
}

void TeachingSession::press(CommandKind command, const std::string& why) {
  if (const auto g = opt_.settings.session.interface.gesture_for(command)) {
    if (command == CommandKind::Undo) ++stats_.undos;
    if (command == CommandKind::Run) ++stats_.runs;
    gesture(*g, cell_.world->X_world_tcp().translation(), false, why);
    return;
  }
  const double t = cell_.world->time();
  const std::string button(button_name(command));
  if (writer_) writer_->write(session::ButtonPress{t, button});
  ++stats_.buttons;
  if (command == CommandKind::Undo) ++stats_.undos;
  if (command == CommandKind::Run) ++stats_.runs;
  hand_.release();
  for (auto& e : cell_.session->on_button(command, t)) heard(e);
  if (cell_.world->held_object() >= 0) last_held_ = cell_.world->held_object();
  annotate(t, cell_.world->time(), "button", {{"button", button}, {"why", why}});
  if (opt_.progress)
    opt_.progress({cell_.world->time(), case_index_ >= 0 && case_index_ < int(plan_.cases.size()) ? plan_.cases[std::size_t(case_index_)].name : std::string(),
                   stats_.commands_applied, stats_.hints, stats_.undos, stats_.test_runs});
  cell_.world->arm_guiding();
  hand_.release();
  hands_off(0.3);
}

double TeachingSession::highest_rim() const {
  double h = 0.0;
  for (const auto& f : scenario().fixtures)
    if (f.kind == world::FixtureKind::Container) h = std::max(h, f.rim_height);
  return h;
}

std::optional<TeachingSession::SeenObject> TeachingSession::object_in_rectangle() const {
  for (const auto& o : cell_.world->objects()) {
    const Eigen::Vector3d p = o.X_world_object.translation();
    if (inside_rectangle(p) && p.z() < 0.06 && o.v_world.norm() < 0.01)
      return SeenObject{o.class_name, o.X_world_object};
  }
  return std::nullopt;
}

bool TeachingSession::wait_for_object(double timeout) {
  const double t_end = cell_.world->time() + timeout;
  while (cell_.world->time() < t_end) {
    if (object_in_rectangle()) return true;
    hands_off(0.25);
  }
  return false;
}

double TeachingSession::folded_yaw(const SeenObject& o) const {
  const auto* c = cell_.world->cell().find_class(o.cls);
  if (!c || c->symmetry.continuous) return 0.0;
  const double yaw = std::atan2(o.X.linear()(1, 0), o.X.linear()(0, 0));
  return std::remainder(yaw, c->symmetry.period);
}

const world::FixtureConfig* TeachingSession::dip_into(const PlaceRef& p) const {
  if (p.frame != PlaceRef::Frame::Fixture || p.xyz.z() >= 0) return nullptr;
  const auto* f = scenario().find_fixture(p.fixture);
  return f && f->kind == world::FixtureKind::Container ? f : nullptr;
}

bool TeachingSession::dip_missed(const world::FixtureConfig& c) const {
  const int id = cell_.world->held_object();
  if (id < 0) return true;
  const auto o = cell_.world->object(id);
  const auto* cls = o ? cell_.world->cell().find_class(o->class_name) : nullptr;
  if (!cls) return true;
  const auto* role = scenario().role_of_class(o->class_name);
  const double depth = role && role->kind == ::task::RoleKind::DipAndReturn && role->fixture == c.name ? role->depth : 0.0;
  const Eigen::Vector3d p = o->X_world_object.translation();
  const double bottom = p.z() - 0.5 * cls->height();
  return !world::over_footprint(c, p) || c.rim_height - bottom < depth;
}

void TeachingSession::start_at_home() {
  auto q = guiding_posture(cell_.world->robot_model(), cell_.world->X_world_base(), places_["start"], kHeading);
  if (q) cell_.world->reset_arm(*q);
  else stats_.notes.push_back("home pose unreachable");
  yaw_ = kHeading;
  hands_off(0.5);
}

const FeedbackEvent* TeachingSession::find(const std::vector<FeedbackEvent>& ev, FeedbackKind k, const std::string& code) {
  for (const auto& e : ev)
    if (e.kind == k && (code.empty() || e.code == code)) return &e;
  return nullptr;
}

const FeedbackEvent* TeachingSession::find_applied(const std::vector<FeedbackEvent>& ev, CommandKind k) {
  for (const auto& e : ev)
    if (e.applied(k)) return &e;
  return nullptr;
}

std::string TeachingSession::input_of(const FeedbackEvent& e) {
  if (const auto* t = e.get<TransitionTaught>()) return t->input;
  if (const auto* b = e.get<BranchTaken>()) return b->input;
  return {};
}

std::string TeachingSession::reached_of(const FeedbackEvent& e) {
  const auto* t = e.get<TransitionTaught>();
  return t ? t->to : std::string();
}

bool TeachingSession::draw_error(const char* type, double p) {
  ++stats_.opportunities[type];
  if (!err_rng_.chance(p)) return false;
  ++stats_.errors[type];
  annotate(cell_.world->time(), cell_.world->time(), "error", {{"error", type}});
  return true;
}

void TeachingSession::repair_forgotten_branch() {
  std::optional<Eigen::Vector3d> place;
  if (branch_forgotten_) place = forgotten_branch_place_;
  else if (const auto it = places_.find(current_label_); it != places_.end()) place = it->second;
  if (place && (cell_.world->X_world_tcp().translation() - *place).norm() > 0.01) guide_to(*place, kHeading);
  press(CommandKind::Branch, "repair: branch forgotten");
  branch_forgotten_ = false;
  pending_branch_ = true;
}

void TeachingSession::undo(const std::string& why) {
  press(CommandKind::Undo, why);
  if (!applied_.empty()) applied_.pop_back();
}

}  // namespace ersa::op
