#include "operator/virtual_operator.hpp"

#include "cell/motion_recorder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>

#include "cell/cameras.hpp"
#include "cell/cell_perception.hpp"
#include "cell/world_scene.hpp"
#include "ersa/session_log.hpp"
#include "ersa/stage_clock.hpp"
#include "operator/arrival_rectangle.hpp"
#include "operator/live_port.hpp"
#include "operator/researcher_cell.hpp"
#include "operator/diagnosis.hpp"
#include "operator/guiding_driver.hpp"
#include "operator/plan_places.hpp"
#include "operator/programming_session.hpp"
#include "operator/random.hpp"
#include "render/frame_io.hpp"
#include "render/renderer.hpp"
#include "robot/inverse_kinematics.hpp"
#include "task/task_run.hpp"
#include "world/cell_robot_port.hpp"
#include "world/world.hpp"

namespace ersa::op {

task::Scenario teaching_scenario(const task::Scenario& scenario, const Plan& plan) {
  task::Scenario s = scenario;
  if (plan.occupied_crosses.empty()) return s;
  world::FixtureConfig* marks = nullptr;
  for (auto& f : s.fixtures)
    if (f.name == plan.setup_marks && f.kind == world::FixtureKind::Marks) marks = &f;
  if (!marks) throw std::runtime_error("plan setup: scenario '" + s.name + "' has no marks fixture '" + plan.setup_marks + "'");
  for (int c : plan.occupied_crosses) {
    bool have = false;
    for (int o : marks->occupied) have = have || o == c;
    if (!have) marks->occupied.push_back(c);
  }
  return s;
}

namespace {

// The participant's natural gripper heading: turned by pi about world z from the reference's,
// which keeps the last joint mid-range (docs/operator.md); a parallel gripper grasps the same.
constexpr double kHeading = M_PI;
constexpr double kRegraspClearRadius_m = 0.05;  // objects this near the case object's place are taken away before it is put back

std::optional<GestureKind> gesture_of(Action a) {
  switch (a) {
    case Action::AbsoluteMove: return GestureKind::PinDown;
    case Action::RelativeMove: return GestureKind::PinUp;
    case Action::Save: return GestureKind::TwistCw;
    case Action::Restore: return GestureKind::TwistCcw;
    case Action::Link: return GestureKind::Circle;
    default: return std::nullopt;
  }
}

// What the participant remembers about a step that changed the program.
struct Applied {
  int step = -1;
  Eigen::Vector3d p_arm = Eigen::Vector3d::Zero();  // where the arm was (the state's place)
  double yaw = 0;
};

enum class StepOutcome { Done, Rewind, GaveUp, Repair };
enum class CaseOutcome { Done, Failed, Repair };

class Session {
 public:
  Session(const task::Scenario& scenario, const Plan& plan, const Profile& profile, const TeachOptions& opt)
      : plan_(plan), prof_(profile), opt_(opt), rng_(opt.seed), err_rng_(opt.seed ^ 0x5bd1e995ULL), ask_rng_(opt.seed ^ 0x9e3779b97f4a7c15ULL) {
    auto w = world::World::create(teaching_scenario(scenario, plan));
    if (!w) throw std::runtime_error(w.error().message);
    world_ = std::move(*w);
    task_ = std::make_unique<::task::TaskRun>(*world_, teaching_scenario(scenario, plan));
    port_ = std::make_unique<world::CellRobotPort>(*world_, opt.settings.motion);
    cell::CellPerceptionConfig pc = opt.settings.perception;
    pc.seed = opt.seed;
    renderer_ = nullptr;
    perception_ = std::make_unique<cell::CellPerception>(*world_, pc);
    live_ = std::make_unique<LivePort>(*world_, *port_, [this](LivePort::Motion m, bool starting) {
      if (m == LivePort::Motion::Move && starting) hand_.release();  // the robot moves by itself: the hand lets go
    });
    session_ = std::make_unique<ProgrammingSession>(*live_, *perception_, world_->robot_model(), world_->X_world_base(),
                                                    opt.settings.session);
    gesture_limits_ = gesture_limits(opt.settings.session.recognizer);
    driver_ = std::make_unique<GuidingDriver>(*world_, hand_, 1.0 / opt.sample_rate_hz);
    if (!opt.out_dir.empty()) {
      std::filesystem::create_directories(opt.out_dir);
      session::Header h;
      h.rate_hz = opt.sample_rate_hz;
      h.scenario = opt.scenario_name;
      h.seed = opt.seed;
      h.source = "simulated";
      h.extra = {{"profile", prof_.name}};
      auto wr = session::SessionWriter::open(opt.out_dir + "/session.jsonl", h);
      if (!wr) throw std::runtime_error(wr.error().message);
      writer_ = std::make_unique<session::SessionWriter>(std::move(*wr));
      if (opt.keyframes) std::filesystem::create_directories(opt.out_dir + "/keyframes");
      if (opt.motion_rate_hz > 0) {
        motion_ = std::make_unique<cell::MotionRecorder>(opt.out_dir + "/motion.jsonl", *world_, opt.motion_rate_hz);
        world_->set_step_observer([this](const world::World& w) { motion_->sample(w); });
      }
    }
    labels_["start"] = "start";
    places_["start"] = resolve_place(plan.home_place, task_->scenario());
  }

  TeachResult run() {
    const auto wall0 = std::chrono::steady_clock::now();
    start_at_home();
    const bool ok = teach_from(0, 0, false);
    stats_.finished = ok;
    if (ok && prof_.recovery.test_run_after_teaching) test_and_repair();
    if (stats_.outcome == "completed" && !stats_.finished) stats_.outcome = "gave_up";
    hands_off(0.5);
    session_->finish();
    stats_.teach_time_s = world_->time();
    if (motion_) {
      world_->set_step_observer({});
      if (!motion_->close()) throw std::runtime_error(motion_->error());
    }
    TeachResult r;
    r.program = session_->programmer().program();
    r.feedback = session_->feedback();
    r.program_versions = session_->program_versions();
    r.stats = stats_;
    r.physics_faults = world_->fault_report();
    r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return r;
  }

 private:
  // ---------------------------------------------------------------- streams and the hand
  void on_sample(const world::World& w) {
    session::Sample s;
    s.t = w.time();
    for (int i = 0; i < 7; ++i) s.q[i] = w.q()[i];
    s.gripper = w.gripper_reading();
    if (writer_) {
      stage::Scope logging(stage::Stage::Logging);
      writer_->write(s);
    }
    for (auto& e : session_->on_sample(s)) heard(e);
  }
  void heard(const FeedbackEvent& e) {
    const bool taught = e.kind == FeedbackKind::Applied && e.command() != CommandKind::Undo;
    if (taught) ++stats_.commands_applied;
    if (writer_) {
      session::Event ev;
      ev.t = std::max(world_->time(), last_event_t_);
      last_event_t_ = ev.t;
      ev.kind = "feedback";
      ev.data = {{"feedback", std::string(to_string(e.kind))}, {"code", e.code}, {"message", e.message}};
      writer_->write(ev);
    }
    if (taught && e.command() != CommandKind::Branch && e.command() != CommandKind::Variable) keyframe(e.code);
    inbox_.push_back(e);
  }
  void annotate(double t0, double t1, const std::string& intent, nlohmann::json data) {
    if (!writer_) return;
    session::Annotation a;
    a.t_start = t0;
    a.t_end = std::max(t0, t1);
    a.intent = intent;
    a.data = std::move(data);
    writer_->write(a);
  }
  void keyframe(const std::string& code) {
    if (!writer_ || !opt_.keyframes) return;
    try {
      if (!study_) {
        renderer_ = std::make_shared<render::Renderer>();
        scene_ = std::make_unique<cell::WorldScene>(*world_);
        auto cams = cell::cell_cameras(world_->cell(), world_->robot_model());
        const auto* c = cell::find_camera(cams, "study");
        if (!c) return;
        study_ = std::make_unique<cell::CellCamera>(*c);
      }
      cell::CameraFrame frame;
      {
        stage::Scope render(stage::Stage::Render);
        scene_->update(*world_);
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

  HandPath new_path() {
    HandTarget h = target_at(world_->X_world_tcp());
    h.yaw = yaw_;
    TremorConfig tr;
    tr.rms_m = rng_.uniform(0.1e-3, 0.3e-3);
    return HandPath(h, world_->time(), tr, rng_.next());
  }
  void run(const HandPath& path) {
    world_->arm_guiding();
    driver_->run_until(path.end_time(), &path, [this](const world::World& w) { on_sample(w); });
  }
  void hands_off(double seconds) {
    world_->arm_guiding();
    hand_.release();
    driver_->run_until(world_->time() + seconds, nullptr, [this](const world::World& w) { on_sample(w); });
  }
  double pause() { return rng_.uniform(prof_.speed.pause[0], prof_.speed.pause[1]); }

  // Guides the TCP to p with the gripper heading yaw (precision noise of the profile).
  void guide_to(const Eigen::Vector3d& p_goal, double yaw) {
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

  // Back to an earlier state's place after undos: a person lifts what the arm holds out of the
  // container (and clear of the table's objects) before moving it sideways, and lowers it at the
  // place, rather than dragging it through the rim.
  void guide_back_to(const Eigen::Vector3d& p_goal, double yaw) {
    const double z_safe = highest_rim() + 0.15;
    const Eigen::Vector3d p0 = world_->X_world_tcp().translation();
    if (p0.z() < z_safe && std::hypot(p_goal.x() - p0.x(), p_goal.y() - p0.y()) > 0.05) {
      guide_to(Eigen::Vector3d(p0.x(), p0.y(), z_safe), yaw_);
      guide_to(Eigen::Vector3d(p_goal.x(), p_goal.y(), std::max(z_safe, p_goal.z())), yaw);
    }
    guide_to(p_goal, yaw);
  }

  void gesture(GestureKind kind, const Eigen::Vector3d& circle_center, bool botch, const std::string& label) {
    HandPath path = new_path();
    PerformedGesture g = append_gesture(path, kind, prof_.gestures, rng_, circle_center, botch, gesture_limits_);
    path.hold(pause());
    run(path);
    ++stats_.gestures_performed;
    annotate(g.t_start, g.t_end, std::string(to_string(kind)),
             {{"label", label}, {"botched", botch}, {"amplitude", g.amplitude}, {"duration", g.duration}});
  }

  void press(CommandKind command, const std::string& why) {
    const double t = world_->time();
    const std::string button(button_name(command));
    if (writer_) writer_->write(session::ButtonPress{t, button});
    ++stats_.buttons;
    if (command == CommandKind::Undo) ++stats_.undos;
    if (command == CommandKind::Run) ++stats_.runs;
    hand_.release();
    for (auto& e : session_->on_button(command, t)) heard(e);
    if (world_->held_object() >= 0) last_held_ = world_->held_object();
    annotate(t, world_->time(), "button", {{"button", button}, {"why", why}});
    if (opt_.progress)
      opt_.progress({world_->time(), case_index_ >= 0 && case_index_ < int(plan_.cases.size()) ? plan_.cases[std::size_t(case_index_)].name : std::string(),
                     stats_.commands_applied, stats_.hints, stats_.undos, stats_.test_runs});
    world_->arm_guiding();
    hand_.release();
    hands_off(0.3);
  }

  // ---------------------------------------------------------------- the cell as the participant sees it
  struct SeenObject {
    std::string cls;
    Eigen::Isometry3d X;
  };
  const ::task::Scenario& scenario() const { return task_->scenario(); }
  const world::FixtureConfig& area() const { return scenario().arrival_area(); }
  // The top of the highest container: what a held object is lifted over before it moves sideways.
  double highest_rim() const {
    double h = 0.0;
    for (const auto& f : scenario().fixtures)
      if (f.kind == world::FixtureKind::Container) h = std::max(h, f.rim_height);
    return h;
  }
  // A point in the arrival rectangle's own frame (turned by its yaw), as |x|, |y| from its centre.
  Eigen::Vector2d rectangle_local_abs(const Eigen::Vector3d& p) const { return op::rectangle_local_abs(area(), p); }
  // Where the participant takes an object to be "in the rectangle" (its centre inside the outline).
  bool inside_rectangle(const Eigen::Vector3d& p) const { return op::inside_rectangle(area(), p); }
  std::optional<SeenObject> object_in_rectangle() const {
    for (const auto& o : world_->objects()) {
      const Eigen::Vector3d p = o.X_world_object.translation();
      if (inside_rectangle(p) && p.z() < 0.06 && o.v_world.norm() < 0.01)
        return SeenObject{o.class_name, o.X_world_object};
    }
    return std::nullopt;
  }
  bool wait_for_object(double timeout) {
    const double t_end = world_->time() + timeout;
    while (world_->time() < t_end) {
      if (object_in_rectangle()) return true;
      hands_off(0.25);
    }
    return false;
  }
  double folded_yaw(const SeenObject& o) const {
    const auto* c = world_->cell().find_class(o.cls);
    if (!c || c->symmetry.continuous) return 0.0;
    const double yaw = std::atan2(o.X.linear()(1, 0), o.X.linear()(0, 0));
    return std::remainder(yaw, c->symmetry.period);
  }
  // A place below a container's rim: the participant puts the held object into it (a dip).
  const world::FixtureConfig* dip_into(const PlaceRef& p) const {
    if (p.frame != PlaceRef::Frame::Fixture || p.xyz.z() >= 0) return nullptr;
    const auto* f = scenario().find_fixture(p.fixture);
    return f && f->kind == world::FixtureKind::Container ? f : nullptr;
  }
  bool is_dip(const PlaceRef& p) const { return dip_into(p) != nullptr; }
  // After a dip into `c`: the held object's centre not over the container's inner footprint or, when
  // its role dips into `c` (dip_and_return), its bottom not the role's depth below the rim (the
  // task checker's criterion); or nothing held.
  bool dip_missed(const world::FixtureConfig& c) const {
    const int id = world_->held_object();
    if (id < 0) return true;
    const auto o = world_->object(id);
    const auto* cls = o ? world_->cell().find_class(o->class_name) : nullptr;
    if (!cls) return true;
    const auto* role = scenario().role_of_class(o->class_name);
    const double depth = role && role->kind == ::task::RoleKind::DipAndReturn && role->fixture == c.name ? role->depth : 0.0;
    const Eigen::Vector3d p = o->X_world_object.translation();
    const double bottom = p.z() - 0.5 * cls->height();
    return !world::over_footprint(c, p) || c.rim_height - bottom < depth;
  }
  Eigen::Vector3d resolve(const PlaceRef& p) const { return resolve_place(p, scenario(), object_); }

  void start_at_home() {
    auto q = guiding_posture(world_->robot_model(), world_->X_world_base(), places_["start"], kHeading);
    if (q) world_->reset_arm(*q);
    else stats_.notes.push_back("home pose unreachable");
    yaw_ = kHeading;
    hands_off(0.5);
  }

  // ---------------------------------------------------------------- checking what was heard
  static const FeedbackEvent* find(const std::vector<FeedbackEvent>& ev, FeedbackKind k, const std::string& code = {}) {
    for (const auto& e : ev)
      if (e.kind == k && (code.empty() || e.code == code)) return &e;
    return nullptr;
  }
  static const FeedbackEvent* find_applied(const std::vector<FeedbackEvent>& ev, CommandKind k) {
    for (const auto& e : ev)
      if (e.applied(k)) return &e;
    return nullptr;
  }
  // The input an applied transition (or a pending branch) requires, and the state it reached.
  static std::string input_of(const FeedbackEvent& e) {
    if (const auto* t = e.get<TransitionTaught>()) return t->input;
    if (const auto* b = e.get<BranchTaken>()) return b->input;
    return {};
  }
  static std::string reached_of(const FeedbackEvent& e) {
    const auto* t = e.get<TransitionTaught>();
    return t ? t->to : std::string();
  }
  bool notices() { return rng_.chance(prof_.recovery.notice_probability); }
  bool notices(double p) { return rng_.chance(p); }
  bool draw_error(const char* type, double p) {
    ++stats_.opportunities[type];
    if (!err_rng_.chance(p)) return false;
    ++stats_.errors[type];
    annotate(world_->time(), world_->time(), "error", {{"error", type}});
    return true;
  }
  // BRANCH perceives from where the arm is: go back to where it should have been pressed (a
  // forgotten one), else to where the current state was reached (pressed anywhere else the camera
  // sees something else), press it, and let the step guide to its target again.
  void repair_forgotten_branch() {
    std::optional<Eigen::Vector3d> place;
    if (branch_forgotten_) place = forgotten_branch_place_;
    else if (const auto it = places_.find(current_label_); it != places_.end()) place = it->second;
    if (place && (world_->X_world_tcp().translation() - *place).norm() > 0.01) guide_to(*place, kHeading);
    press(CommandKind::Branch, "repair: branch forgotten");
    branch_forgotten_ = false;
    pending_branch_ = true;
  }
  void undo(const std::string& why) {
    press(CommandKind::Undo, why);
    if (!applied_.empty()) applied_.pop_back();
  }

  // ---------------------------------------------------------------- one plan step
  StepOutcome do_step(const PlanCase& pc, int j, bool allow_errors) {
    const PlanStep& st = pc.steps[j];
    // A question before the step. The answer confirms it (then no error is injected into it; the
    // error draws still consume their numbers, so participants stay comparable across ask rates)
    // or points at an earlier error, which is repaired first.
    bool asked = false;
    if (st.action == Action::Link && prof_.loops == LoopStrategy::DemonstrateTwice && !st.demonstrate.empty() && !linking_instead_)
      return demonstrate_loop(pc, j, allow_errors);
    // No questions inside a demonstration: the participant repeats what it just did.
    if (!in_demonstration_ && st.action != Action::Guide && prof_.recovery.ask_probability > 0 &&
        ask_rng_.chance(prof_.recovery.ask_probability)) {
      asked = true;
      const Diagnosis d = ask_researcher("question before step " + (st.label.empty() ? std::string(to_string(st.action)) : st.label));
      if (!hint_confirms_step(d, pc, j)) {
        repair_ = d;
        return StepOutcome::Repair;
      }
    }
    const double error_gate = asked ? 0.0 : 1.0;
    if (st.action == Action::Save && allow_errors && draw_error("forgot_save", error_gate * prof_.errors.forgot_save)) return StepOutcome::Done;
    if (st.action == Action::Branch && allow_errors && draw_error("forgot_branch", error_gate * prof_.errors.forgot_branch)) {
      branch_forgotten_ = true;
      forgotten_branch_place_ = world_->X_world_tcp().translation();  // where it should have been pressed
      return StepOutcome::Done;
    }
    int failures = 0;
    bool hinted = false;
    for (int attempt = 0; attempt < prof_.recovery.max_attempts; ++attempt) {
      if (failures >= prof_.recovery.hint_after_failures && !hinted && !in_demonstration_) {
        hinted = true;
        const Diagnosis d = ask_researcher("step " + (st.label.empty() ? std::string(to_string(st.action)) : st.label) + " failed " +
                                           std::to_string(failures) + " time(s)");
        if (!hint_confirms_step(d, pc, j)) {
          repair_ = d;
          return StepOutcome::Repair;
        }
      }
      const bool errors_ok = allow_errors && !hinted;
      // Where to do it.
      Eigen::Vector3d circle_center = Eigen::Vector3d::Zero();
      if (st.action == Action::Link) {
        const auto it = places_.find(st.link_to);
        Eigen::Vector3d target = it != places_.end() ? it->second : world_->X_world_tcp().translation();
        if (errors_ok && attempt == 0 && draw_error("wrong_link", error_gate * prof_.errors.wrong_link)) {
          // The circle over another state's place (one the participant confuses with it).
          for (const auto& [lab, p] : places_)
            if ((p - target).norm() > 0.05 && lab != current_label_) {
              target = p;
              if (rng_.chance(0.5)) break;
            }
        }
        circle_center = target;
        guide_to(target + Eigen::Vector3d(0, 0, plan_.link_circle_height), kHeading);
      } else if (st.at) {
        double yaw = kHeading;
        if (st.align_object) yaw = kHeading + object_yaw_;
        else if (st.action == Action::RelativeMove || st.action == Action::Guide || st.action == Action::Gripper) yaw = yaw_;
        PlaceRef place = *st.at;
        // After a rolled loop the case goes on where the second iteration ended: one loop step on.
        if (place.mark >= 0 && !in_demonstration_ && case_index_ == shift_case_ && j > shift_after_step_)
          place.mark = std::clamp(place.mark + cross_shift_, 0, int(scenario().fixture(place.fixture).positions.size()) - 1);
        // After a hint on a dip that kept missing, the researcher points at the container's middle.
        if (hinted && is_dip(place)) place.xyz.x() = place.xyz.y() = 0.0;
        guide_to(resolve(place), yaw);
      }
      if (st.action == Action::Guide) return StepOutcome::Done;
      if (st.action == Action::Branch) {
        // Over the arrival rectangle: wait until an object has arrived (the participant sees it).
        const auto& rc = area();
        const Eigen::Vector3d p = world_->X_world_tcp().translation();
        const bool over_rectangle = std::hypot(p.x() - rc.center[0], p.y() - rc.center[1]) < 0.15;
        if (st.expect == "new_input" && over_rectangle && !wait_for_object(30.0))
          stats_.notes.push_back("no object arrived for " + st.label);
      }
      // Do it.
      inbox_.clear();
      const Eigen::Vector3d p_arm = world_->X_world_tcp().translation();
      bool botch = false;
      if (auto g = gesture_of(st.action)) {
        if (errors_ok) botch = draw_error("botched_gesture", error_gate * prof_.errors.botched_gesture);
        gesture(*g, circle_center, botch, st.label);
      } else if (st.action == Action::ObjectMove) {
        press(CommandKind::ObjectRelativeMove, st.label);
      } else if (st.action == Action::Gripper) {
        press(CommandKind::Gripper, st.label);
      } else if (st.action == Action::Branch) {
        press(CommandKind::Branch, st.label);
      }
      // Judge what was heard against the intent.
      const std::optional<CommandKind> meant = command_of(st.action);
      const FeedbackEvent* applied = nullptr;
      const FeedbackEvent* other = nullptr;
      for (const auto& e : inbox_)
        if (e.kind == FeedbackKind::Applied) (e.command() == meant ? applied : other) = &e;
      const FeedbackEvent* refused = find(inbox_, FeedbackKind::Refused);
      if (other && !applied) {  // something else was applied (a gesture taken for another)
        ++failures;
        if (notices()) undo("feedback: " + other->message);
        else ++stats_.unnoticed["wrong_command"];
        continue;
      }
      if (!applied && st.action == Action::Link && refused && !notices(prof_.recovery.refused_link())) {
        // Believes the loop closed: goes on as if it had been.
        ++stats_.unnoticed["refused_link"];
        current_label_ = st.link_to;
        return StepOutcome::Done;
      }
      if (!applied) {
        ++failures;
        // The refusal says what is missing (no branch with an object; an epsilon beside an input or
        // a second epsilon where the meant branch would have given a new input): press BRANCH.
        if (refused && (branch_forgotten_ || refused->code == feedback::kNoObjectBranch ||
                        refused->code == feedback::kEpsilonBesideInput))
          repair_forgotten_branch();
        continue;  // not recognized / refused: try again
      }
      // Applied: is it what was meant?
      if (st.action == Action::Branch) {
        const std::string in = input_of(*applied);
        pending_branch_ = true;
        if (st.expect == "s0" && in != "s0") stats_.notes.push_back("branch at " + current_label_ + " saw an object (" + in + ")");
        applied_.push_back({j, p_arm, yaw_});
        return StepOutcome::Done;
      }
      bool wrong = false, wrong_input = false;
      std::string why;
      const std::string input = input_of(*applied);
      // The participant meant a branch before this step (pressed or forgotten): the transition
      // should carry its input, not epsilon.
      const bool want_input = pending_branch_ || branch_forgotten_;
      if (!input.empty() && want_input != (input != "epsilon")) wrong = wrong_input = true, why = "input " + input;
      if (st.action == Action::Link) {
        const auto it = labels_.find(st.link_to);
        if (it != labels_.end() && reached_of(*applied) != it->second) wrong = true, why = "linked to " + reached_of(*applied);
      }
      if (wrong) {
        ++failures;
        if (notices(wrong_input ? prof_.recovery.notice_probability : prof_.recovery.wrong_state())) {
          undo("feedback contradicts the intent: " + why);
          if (branch_forgotten_) repair_forgotten_branch();
          continue;
        }
        ++stats_.unnoticed[wrong_input ? "forgot_branch" : "wrong_link"];
      }
      // A dip into the container: the participant sees (wrist image, the object against the rim)
      // whether the held object went in deep enough, and notices a miss with its probability.
      if (!wrong && st.at && is_dip(*st.at) && dip_missed(*dip_into(*st.at))) {
        ++failures;
        ++stats_.errors["missed_dip"];
        if (notices()) {
          undo("saw the object miss the container");
          // Out again, clear of the rim, before trying once more.
          Eigen::Vector3d up = world_->X_world_tcp().translation();
          up.z() = std::max(up.z(), dip_into(*st.at)->rim_height + 0.15);
          guide_to(up, yaw_);
          continue;
        }
        ++stats_.unnoticed["missed_dip"];
      }
      pending_branch_ = false;
      branch_forgotten_ = false;
      if (st.action != Action::Link && !st.label.empty()) {
        labels_[st.label] = reached_of(*applied);
        places_[st.label] = st.action == Action::Restore ? world_->X_world_tcp().translation() : p_arm;
        yaws_[st.label] = yaw_;
        current_label_ = st.label;
      } else if (st.action == Action::Link) {
        current_label_ = st.link_to;
      }
      applied_.push_back({j, p_arm, yaw_});
      // A restore of a variable never saved: the warning says so.
      if (st.action == Action::Restore && (find(inbox_, FeedbackKind::Warning, feedback::kRestoreNotSaved) ||
                                           find(inbox_, FeedbackKind::Warning, feedback::kVariableNotSet))) {
        if (notices(prof_.recovery.restore_warning())) {
          undo("warning: restore before save");
          return StepOutcome::Rewind;
        }
        ++stats_.unnoticed["forgot_save"];
      }
      return StepOutcome::Done;
    }
    stats_.notes.push_back("gave up on step " + st.label + " (" + to_string(st.action) + ")");
    return StepOutcome::GaveUp;
  }

  // ---------------------------------------------------------------- loops demonstrated twice
  // Instead of the link at step j: the researcher occupies the demonstration crosses, the
  // participant teaches the loop body once more (the link's `demonstrate` steps, where the second
  // iteration goes) and presses LOOP; the programmer rolls the two iterations into the loop the
  // link would have closed. A demonstration the programmer does not take as a loop (a botched or
  // imprecise one: LOOP is refused) is undone and made again; after kDemonstrations the participant
  // links as the plan says. No wrong link is possible on this path.
  static constexpr int kDemonstrations = 2;
  StepOutcome demonstrate_loop(const PlanCase& pc, int j, bool allow_errors) {
    const PlanStep& link = pc.steps[j];
    PlanCase demo{pc.name, pc.when_state, pc.sees, link.demonstrate};
    for (int attempt = 0; attempt < kDemonstrations; ++attempt) {
      occupy_demonstration_crosses();
      const std::size_t before = applied_.size();
      const std::string label_before = current_label_;
      in_demonstration_ = true;
      StepOutcome o = StepOutcome::Done;
      for (int k = 0; k < int(demo.steps.size()) && o == StepOutcome::Done; ++k) o = do_step(demo, k, allow_errors);
      in_demonstration_ = false;
      for (std::size_t a = before; a < applied_.size(); ++a) applied_[a].step = j;  // all belong to the link's step
      if (o == StepOutcome::Done) {
        inbox_.clear();
        press(CommandKind::RollLoop, "roll the demonstrated loop");
        if (find_applied(inbox_, CommandKind::RollLoop)) {
          applied_.resize(before);  // the roll took the second iteration's changes: one UNDO takes it back
          applied_.push_back({j, world_->X_world_tcp().translation(), yaw_});
          // The program continues where the second iteration ended (p_prev): the rest of the case
          // is taught there, its cross places one loop step on (the crosses of the demonstration
          // stay occupied until the case is taught).
          shift_case_ = case_index_;
          shift_after_step_ = j;
          cross_shift_ = demonstration_cross_shift(pc, j);
          current_label_ = link.link_to;
          pending_branch_ = branch_forgotten_ = false;
          stats_.notes.push_back("loop rolled from two demonstrated iterations (back to " + link.link_to + ")");
          return StepOutcome::Done;
        }
        const FeedbackEvent* refused = find(inbox_, FeedbackKind::Refused);
        stats_.notes.push_back("LOOP refused after the demonstration: " + (refused ? refused->message : std::string("no answer")));
      }
      // Take the demonstration back and make it again from where the first iteration ended.
      while (applied_.size() > before) undo("the demonstration was not taken as a loop");
      current_label_ = label_before;
      pending_branch_ = session_->programmer().pending().has_value();
      branch_forgotten_ = false;
      if (const auto p = places_.find(current_label_); p != places_.end())
        guide_to(p->second, yaws_.count(current_label_) ? yaws_[current_label_] : kHeading);
    }
    clear_demonstration_crosses();
    stats_.notes.push_back("links the loop to " + link.link_to + " instead of demonstrating it");
    linking_instead_ = true;
    const StepOutcome o = do_step(pc, j, allow_errors);
    linking_instead_ = false;
    return o;
  }
  // How many crosses the second iteration went on: its last cross place against the last cross
  // place before the link.
  static int demonstration_cross_shift(const PlanCase& pc, int j) {
    int first = -1, second = -1;
    for (int k = 0; k < j; ++k)
      if (pc.steps[k].at && pc.steps[k].at->mark >= 0) first = pc.steps[k].at->mark;
    for (const auto& d : pc.steps[j].demonstrate)
      if (d.at && d.at->mark >= 0) second = d.at->mark;
    return first >= 0 && second >= 0 ? second - first : 0;
  }
  // The marks fixture the plan's setup lists refer to (the crosses of the study).
  const world::FixtureConfig& setup_marks() const { return scenario().fixture(plan_.setup_marks); }
  bool on_cross(const world::ObjectState& o, int k) const { return on_mark(*world_, setup_marks(), o, k); }
  void occupy_demonstration_crosses() { occupy_marks(*world_, setup_marks(), plan_.demonstration_crosses, stats_.notes); }
  void clear_demonstration_crosses() { clear_marks(*world_, setup_marks(), plan_.demonstration_crosses); }

  // After a rewind the world must match the state teaching resumes in. Undos move the robot and
  // replay the gripper, not what fell: a state reached with the gripper closed on the case's object
  // can be resumed with the gripper closed on nothing (the object was let go later, e.g. by a
  // restore whose save was forgotten, or put down by the undo of another case's grasp), open (an
  // undo's move failed, which leaves the tool as it is) or holding another case's object (the undo
  // of that case's grasp could not move back). Then the
  // participant undoes on to before the case's grasp, the researcher puts an object of the case's
  // class back where the case's object lay (and takes the lost one away), and teaching goes on
  // from the grasp. `j` is the plan step teaching resumes at; it becomes the grasp step.
  void regrasp_if_lost(const PlanCase& pc, int& j) {
    // The plan's GRIPPER steps toggle, from open at the case's start: after an odd number the
    // state holds the case's object.
    int grasp = -1, grippers = 0;
    for (int k = 0; k < j && k < int(pc.steps.size()); ++k)
      if (pc.steps[k].action == Action::Gripper) grasp = k, ++grippers;
    if (grippers % 2 == 0 || pc.sees.empty()) return;
    const int held = world_->held_object();
    const auto held_state = held >= 0 ? world_->object(held) : std::nullopt;
    if (held_state && held_state->class_name == pc.sees) return;
    const std::string lost = held_state ? "a " + held_state->class_name + " object instead of a " + pc.sees + " object" : "nothing";
    const auto it = case_object_.find(case_index_);
    if (it == case_object_.end()) {
      stats_.notes.push_back("resumed with the gripper holding " + lost + "; the case's object is not known");
      return;
    }
    // The state the grasp was taught in: undo until the program is back there.
    std::string before = pc.when_state;
    for (int k = 0; k < grasp; ++k)
      if (!pc.steps[k].label.empty() && pc.steps[k].action != Action::Branch && pc.steps[k].action != Action::Guide) before = pc.steps[k].label;
    const auto target = labels_.find(before);
    if (target == labels_.end()) {
      stats_.notes.push_back("resumed with the gripper holding " + lost + "; the state before the grasp (" + before + ") is not known");
      return;
    }
    const Programmer& pr = session_->programmer();
    const auto state_name = [&] { return pr.spec().states[std::size_t(pr.current_state())].name; };
    for (int guard = 0; state_name() != target->second && pr.undo_depth() > 0 && guard < 2 * int(pc.steps.size()); ++guard)
      undo("the gripper holds " + lost + ": undo back to before the grasp");
    forget_undone_states();
    applied_.clear();
    if (state_name() != target->second) {
      stats_.notes.push_back("resumed with the gripper holding " + lost + " and the grasp could not be undone");
      return;
    }
    // The researcher: the gripper opened where an undo's move failed (a failed move leaves the
    // tool as it is), the lost object away, and -- once the participant has guided the open
    // gripper back to where the grasp was taught -- a fresh one where the case's object lay.
    if (world_->tool_state() == ToolState::Closed) {
      world_->set_gripper(ToolState::Open);
      stats_.notes.push_back("the researcher opened the gripper (the undo of the grasp could not move back)");
      hands_off(0.5);  // what it held drops
    }
    if (last_held_ >= 0 && world_->object(last_held_) && world_->held_object() != last_held_) world_->remove_object(last_held_);
    // What the gripper held instead of the case's object goes too: let go, it may rest on another
    // object (the fingers no longer hold it) and drop onto the case's place once that one is gone.
    if (held >= 0 && world_->object(held) && world_->held_object() != held) world_->remove_object(held);
    // The case's place is cleared as a column, whatever lies above it falls into it.
    const Eigen::Vector3d p_case = it->second.first.translation();
    for (const auto& o : world_->objects())
      if ((o.X_world_object.translation() - p_case).head<2>().norm() < kRegraspClearRadius_m) world_->remove_object(o.id);
    current_label_ = before;
    if (const auto y = yaws_.find(current_label_); y != yaws_.end()) yaw_ = y->second;
    if (const auto p = places_.find(current_label_); p != places_.end()) guide_back_to(p->second, yaw_);
    const int id = world_->spawn_object(pc.sees, it->second.first);
    task_->arrivals().attend(*world_, id);  // its place in the rectangle stays reserved while it is carried
    hands_off(0.3);  // the new object settles between the open fingers
    stats_.notes.push_back("the gripper held " + lost + ": undid the grasp, the researcher put a " + pc.sees +
                           " object back (" + std::to_string(id) + "), teaching again from " + pc.steps[grasp].label);
    object_ = it->second.first;
    object_yaw_ = it->second.second;
    j = grasp;
  }
  // What no longer exists is forgotten (the plan labels of states undone).
  void forget_undone_states() {
    std::set<std::string> names;
    for (const auto& st : session_->programmer().spec().states) names.insert(st.name);
    for (auto it = labels_.begin(); it != labels_.end();) it = names.count(it->second) ? std::next(it) : labels_.erase(it);
  }

  // Undo back to just before the save step of this case, guide back to where that state was
  // reached, and teach on from the save.
  int rewind_to_save(const PlanCase& pc) {
    int save = -1;
    for (int k = 0; k < int(pc.steps.size()); ++k)
      if (pc.steps[k].action == Action::Save) save = k;
    if (save < 0) return -1;
    while (!applied_.empty() && applied_.back().step > save && applied_.back().step >= case_first_applied_step_) undo("rewind to the forgotten save");
    if (!applied_.empty()) guide_back_to(applied_.back().p_arm, applied_.back().yaw);
    return save;
  }

  // ---------------------------------------------------------------- the researcher and repairs
  // The participant asks; the researcher diagnoses the program taught so far against the task
  // (operator/diagnosis.hpp) and says the next correct action. Counted by kind.
  Diagnosis ask_researcher(const std::string& why) {
    const Programmer& pr = session_->programmer();
    const Diagnosis d = diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), plan_);
    ++stats_.hints;
    ++stats_.hints_by_kind[to_string(d.kind)];
    annotate(world_->time(), world_->time(), "hint",
             {{"why", why}, {"kind", to_string(d.kind)}, {"answer", std::string(to_string(d.action))},
              {"case", d.plan_case >= 0 ? plan_.cases[d.plan_case].name : std::string()}, {"step", d.plan_step},
              {"label", d.step_label}, {"at", d.at_state}, {"undo_to", d.undo_to}, {"undo_transitions", d.undo_transitions},
              {"message", d.message}});
    return d;
  }
  // The hint says to do what the participant is trying (at step j of case pc, or the BRANCH just
  // before it): go on with the step, now without an injected error.
  bool hint_confirms_step(const Diagnosis& d, const PlanCase& pc, int j) const {
    if (d.kind == DiagnosisKind::Correct || d.needs_undo() || d.plan_case != case_index_) return d.kind == DiagnosisKind::Correct;
    if (d.plan_step == j) return true;
    for (int k = d.plan_step; k >= 0 && k < j; ++k)
      if (pc.steps[k].action != Action::Branch && pc.steps[k].action != Action::Guide) return false;
    return d.plan_step >= 0 && d.plan_step < j;
  }
  std::string label_of(const std::string& state) const {
    if (state == "start") return "start";
    for (const auto& [label, name] : labels_)
      if (name == state) return label;
    return {};
  }
  // Undo back to where the diagnosis points, forget what was undone, guide the arm back to where
  // that state was taught, and say where in the plan teaching goes on (resume_).
  bool rewind(const Diagnosis& first) {
    const Programmer& pr = session_->programmer();
    Diagnosis d = first;
    for (int round = 0; round < 4 && d.needs_undo(); ++round) {
      for (int guard = 0; int(pr.spec().transitions.size()) > d.keep_transitions && guard < 400; ++guard)
        press(CommandKind::Undo, "repair: undo back to " + d.undo_to);
      d = diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), plan_);
    }
    if (pr.pending() && d.action == Action::Branch) {
      press(CommandKind::Undo, "repair: branch again");
      d = diagnose(pr.program(), pr.current_state(), pr.pending().has_value(), plan_);
    }
    forget_undone_states();
    applied_.clear();
    branch_forgotten_ = false;
    pending_branch_ = pr.pending().has_value();
    if (d.kind == DiagnosisKind::Correct || d.needs_undo() || d.plan_case < 0) {
      stats_.notes.push_back("repair: nothing to re-teach (" + d.message + ")");
      return false;
    }
    resume_ = d;
    // The program now continues in at_state; teaching goes on there (a RUN first when the program
    // is elsewhere, e.g. a case that is not taught yet).
    const std::string label = label_of(d.at_state);
    current_label_ = label.empty() ? current_label_ : label;
    if (d.kind != DiagnosisKind::MissingCase && pr.current_state() < int(pr.spec().states.size()) &&
        pr.spec().states[pr.current_state()].name == d.at_state) {
      const auto p = places_.find(current_label_);
      const auto y = yaws_.find(current_label_);
      if (p != places_.end()) guide_back_to(p->second, y != yaws_.end() ? y->second : kHeading);
      resume_in_place_ = true;
    } else {
      resume_in_place_ = false;
    }
    stats_.notes.push_back("repair: " + d.message);
    return true;
  }

  // The researcher resets the marks before a case is taught again (researcher_cell.hpp).
  void reset_crosses() {
    for (const auto& marks : scenario().fixtures)
      if (marks.kind == world::FixtureKind::Marks) reset_marks(*world_, marks, area(), stats_.notes);
  }

  // No object arrives: the researcher takes what was knocked to the rectangle's edge away.
  bool clear_rectangle_edge() { return clear_area_edge(*world_, area(), stats_.notes); }
  void take_away_from_rectangle(const std::string& keep) { take_away_from_area(*world_, area(), keep, stats_.notes); }

  // No object arrives (the attendant's list is used up): the researcher puts one of class `cls` in
  // the middle of the rectangle, turned with it.
  bool put_into_rectangle(const std::string& cls) {
    if (!world_->cell().find_class(cls) || object_in_rectangle()) return false;
    const int id = put_into_area(*world_, area(), cls, stats_.notes);
    task_->arrivals().attend(*world_, id);
    hands_off(0.5);  // it settles
    return object_in_rectangle().has_value();
  }

  // Teaches the plan from case c, step j (resumed: the program is already where that step goes).
  bool teach_from(int c, int j, bool resumed) {
    for (;;) {
      bool repair = false;
      for (int ci = c; ci < int(plan_.cases.size()); ++ci) {
        const CaseOutcome o = teach_case(ci, ci == c ? j : 0, ci == c && resumed);
        if (o == CaseOutcome::Failed) return false;
        if (o == CaseOutcome::Repair) {
          repair = true;
          break;
        }
      }
      if (!repair) return true;
      if (stats_.repairs >= prof_.recovery.max_repairs) {
        give_up("the researcher's hint needs a repair beyond the participant's limit (" + repair_.message + ")");
        return false;
      }
      ++stats_.repairs;
      if (!rewind(repair_)) return false;
      c = resume_.plan_case;
      j = resume_.plan_step;
      resumed = resume_in_place_;
    }
  }
  void give_up(const std::string& why) {
    if (stats_.outcome == "completed") stats_.outcome = "gave_up";
    if (stats_.gave_up.empty()) stats_.gave_up = why;
    stats_.notes.push_back("gave up: " + why);
  }

  CaseOutcome teach_case(int ci, int j0, bool resumed) {
    const PlanCase& pc = plan_.cases[ci];
    case_index_ = ci;
    if (resumed) {
      if (const auto it = case_object_.find(ci); it != case_object_.end()) object_ = it->second.first, object_yaw_ = it->second.second;
    } else {
      if (taught_.count(ci)) reset_crosses();
      if (pc.when_state != "start") {
        // Run until the program is stuck in the situation this case teaches.
        bool found = false;
        for (int r = 0; r < 8 && !found && world_->time() < plan_.max_session_time_s; ++r) {
          if (!wait_for_object(30.0) && !(clear_rectangle_edge() && wait_for_object(30.0)) && !put_into_rectangle(pc.sees)) break;
          inbox_.clear();
          press(CommandKind::Run, "run until stuck");
          const auto obj = object_in_rectangle();
          const std::string state = session_->programmer().spec().states[session_->programmer().current_state()].name;
          const bool at_case_state = labels_.count(pc.when_state) && labels_[pc.when_state] == state;
          found = obj && obj->cls == pc.sees && at_case_state;
          // Stuck where the case begins, but with an object of another class: one the program has no
          // branch for yet (an arrival order other than the plan's), or a leftover the camera does not
          // report (left on the rectangle's border by an earlier regrasp). Running again would see
          // the same; the researcher takes it away and the attendant brings the next.
          if (!found && obj && at_case_state) take_away_from_rectangle(pc.sees);
        }
        if (!found) {
          stats_.notes.push_back("never stuck at " + pc.when_state + " with a " + pc.sees + " object");
          // Lost: ask the researcher; an earlier error to undo is a repair, anything else the end.
          if (world_->time() < plan_.max_session_time_s) {
            repair_ = ask_researcher("the program never stops at " + pc.when_state + " with a " + pc.sees + " object");
            if (repair_.needs_undo() || (repair_.plan_case >= 0 && repair_.plan_case < ci)) return CaseOutcome::Repair;
          }
          give_up("never stuck at " + pc.when_state + " with a " + pc.sees + " object");
          return CaseOutcome::Failed;
        }
        current_label_ = pc.when_state;
        yaw_ = kHeading;
      } else if (!pc.sees.empty()) {
        // The case is taught with an object of its class, whatever the attendant brought first.
        for (int r = 0; r < 8 && world_->time() < plan_.max_session_time_s; ++r) {
          if (!wait_for_object(30.0) && !put_into_rectangle(pc.sees)) break;
          if (const auto o = object_in_rectangle(); o && o->cls == pc.sees) break;
          take_away_from_rectangle(pc.sees);
        }
      }
      if (auto o = object_in_rectangle()) {
        object_ = o->X;
        object_yaw_ = folded_yaw(*o);
      }
      case_object_[ci] = {object_, object_yaw_};
      taught_.insert(ci);
      j0 = 0;
    }
    case_first_applied_step_ = 0;
    if (!resumed && shift_case_ == ci) shift_case_ = -1, cross_shift_ = 0;
    // A repaired step is done right, and so are the steps before it that a lost grasp makes the
    // participant teach again.
    int right_through = resumed ? j0 : -1;
    if (resumed) regrasp_if_lost(pc, j0);
    for (int j = j0; j < int(pc.steps.size());) {
      const bool allow_errors = j > right_through;
      if (world_->time() > plan_.max_session_time_s) {
        stats_.notes.push_back("session time limit");
        stats_.outcome = "time_limit";
        return CaseOutcome::Failed;
      }
      const StepOutcome o = do_step(pc, j, allow_errors);
      if (o == StepOutcome::GaveUp) {
        give_up("step " + pc.steps[j].label + " (" + to_string(pc.steps[j].action) + ") after " +
                std::to_string(prof_.recovery.max_attempts) + " attempts");
        return CaseOutcome::Failed;
      }
      if (o == StepOutcome::Repair) return CaseOutcome::Repair;
      if (o == StepOutcome::Rewind) {
        int k = rewind_to_save(pc);
        if (k < 0) return CaseOutcome::Failed;
        right_through = k;  // now remembers the save
        regrasp_if_lost(pc, k);
        j = k;
        continue;
      }
      ++j;
    }
    applied_.clear();
    if (shift_case_ == ci) clear_demonstration_crosses();  // the researcher takes the demonstration's cubes away
    return CaseOutcome::Done;
  }

  // The test run after teaching: the run's feedback only (a run error warning and its message).
  // Returns the failure message, empty when the run did not fail.
  std::string final_test_run() {
    if (!wait_for_object(30.0)) {
      stats_.notes.push_back("no object arrived for a test run (the arrival schedule is used up)");
      return {};
    }
    inbox_.clear();
    ++stats_.test_runs;
    press(CommandKind::Run, "test run after teaching");
    const FeedbackEvent* r = find(inbox_, FeedbackKind::Run);
    const RunFinished* run = r ? r->get<RunFinished>() : nullptr;
    if (run) stats_.final_run_end = std::string(to_string(run->end));
    last_run_state_ = run ? run->state : std::string();
    if (const auto* w = find(inbox_, FeedbackKind::Warning, feedback::kRunError)) {
      stats_.notes.push_back("test run failed: " + w->message);
      return w->message.empty() ? std::string("run error") : w->message;
    }
    return {};
  }

  // The participant's own reading of a failed run: "restore of pose variable k which is not set"
  // in the state where the run stopped means the save of that case was forgotten; undo back to the
  // state the save belongs after. Anything else: ask the researcher.
  bool self_diagnose(const std::string& message, Diagnosis& d) const {
    if (message.find("restore of pose variable") == std::string::npos || message.find("not set") == std::string::npos) return false;
    const std::string label = label_of(last_run_state_);
    for (int c = 0; c < int(plan_.cases.size()); ++c) {
      const auto& steps = plan_.cases[c].steps;
      int at = -1;
      for (int k = 0; k < int(steps.size()); ++k)
        if (steps[k].label == label) at = k;
      if (at < 0) continue;
      int save = -1;
      for (int k = 0; k < int(steps.size()); ++k)
        if (steps[k].action == Action::Save && (k <= at + 1)) save = k;
      if (save <= 0) return false;
      std::string before = c == 0 ? "start" : plan_.cases[c].when_state;
      for (int k = 0; k < save; ++k)
        if (!steps[k].label.empty() && steps[k].action != Action::Branch && steps[k].action != Action::Guide) before = steps[k].label;
      const auto it = labels_.find(before);
      if (it == labels_.end()) return false;
      const Program p = session_->programmer().program();
      const auto q = p.find_state(it->second);
      if (!q) return false;
      int keep = int(p.transitions().size());
      for (TransitionId t : p.transitions_from(*q)) keep = std::min(keep, t);
      d = Diagnosis{};
      d.kind = DiagnosisKind::MissingSave;
      d.plan_case = c, d.plan_step = save, d.action = Action::Save, d.step_label = steps[save].label;
      d.at_state = d.undo_to = it->second;
      d.keep_transitions = keep;
      d.undo_transitions = int(p.transitions().size()) - keep;
      d.message = "(the participant's own reading of the failed run) the save after " + before + " is missing: undo back to " + it->second;
      return true;
    }
    return false;
  }

  // Test, and while the test run fails and the participant notices: look at the feedback (or ask),
  // undo back, re-teach, test again; within max_repairs, then give up.
  void test_and_repair() {
    for (;;) {
      const std::string failure = final_test_run();
      if (failure.empty()) return;
      if (!notices(prof_.recovery.failed_run())) {
        ++stats_.unnoticed["failed_run"];
        return;
      }
      if (stats_.repairs >= prof_.recovery.max_repairs) {
        give_up("the test run still fails after " + std::to_string(stats_.repairs) + " repair(s): " + failure);
        return;
      }
      Diagnosis d;
      if (!self_diagnose(failure, d)) {
        d = ask_researcher("the test run failed: " + failure);
        if (d.kind == DiagnosisKind::Correct) {
          // The program is the task's: what failed was the cell's test (a move that timed out, the
          // crosses full of earlier test cubes, no object left). The researcher says so and the
          // session ends as completed; the scored run after the session decides the program.
          stats_.notes.push_back("the researcher: the program is right, the test run failed outside it (" + failure + ")");
          return;
        }
      }
      ++stats_.repairs;
      if (!rewind(d)) return;
      if (!teach_from(resume_.plan_case, resume_.plan_step, resume_in_place_)) {
        stats_.finished = false;
        return;
      }
    }
  }

  const Plan& plan_;
  Profile prof_;
  TeachOptions opt_;
  Rng rng_, err_rng_;
  Rng ask_rng_;  // questions only: drawn only when ask_probability > 0, so other streams stay aligned
  std::unique_ptr<world::World> world_;
  std::unique_ptr<::task::TaskRun> task_;  // after world_: gone before it
  std::unique_ptr<world::CellRobotPort> port_;
  std::unique_ptr<LivePort> live_;
  std::shared_ptr<render::Renderer> renderer_;
  std::unique_ptr<cell::CellPerception> perception_;
  std::unique_ptr<cell::WorldScene> scene_;
  std::unique_ptr<cell::CellCamera> study_;
  std::unique_ptr<ProgrammingSession> session_;
  GestureLimits gesture_limits_{};
  Hand hand_;
  std::unique_ptr<GuidingDriver> driver_;
  std::unique_ptr<session::SessionWriter> writer_;
  std::unique_ptr<cell::MotionRecorder> motion_;
  double last_event_t_ = 0;
  std::vector<FeedbackEvent> inbox_;
  TeachStats stats_;
  double yaw_ = 0.0, object_yaw_ = 0.0;
  Eigen::Isometry3d object_ = Eigen::Isometry3d::Identity();
  std::map<std::string, std::string> labels_;       // plan label -> state name heard in the feedback
  std::map<std::string, Eigen::Vector3d> places_;   // plan label -> where the arm was when it was taught
  std::string current_label_ = "start";
  std::vector<Applied> applied_;
  int case_first_applied_step_ = 0;
  bool pending_branch_ = false, branch_forgotten_ = false;
  Eigen::Vector3d forgotten_branch_place_ = Eigen::Vector3d::Zero();
  std::map<std::string, double> yaws_;              // plan label -> gripper heading when it was taught
  int last_held_ = -1;  // the object last seen in the gripper after a button (the one a rewind may have lost)
  std::map<int, std::pair<Eigen::Isometry3d, double>> case_object_;  // case -> the object it was taught with (pose, folded yaw)
  std::set<int> taught_;                            // cases taught (at least begun) before
  int case_index_ = 0;
  Diagnosis repair_, resume_;
  bool resume_in_place_ = false;
  std::string last_run_state_;
  bool in_demonstration_ = false;  // a loop's second iteration: no questions, no hints
  bool linking_instead_ = false;   // the demonstration failed: the plan's link
  int shift_case_ = -1, shift_after_step_ = -1, cross_shift_ = 0;  // after a rolled loop (demonstrate_loop)
};

}  // namespace

Eigen::Isometry3d X_world_base(const task::Scenario& s) { return world::pose_of(s.robot.base); }

CompareTolerance reference_comparison_tolerance() {
  CompareTolerance tol;
  tol.position_m = 0.02;
  tol.angle_rad = 0.15;
  tol.heading_rad = kHeading;
  tol.world_fixed_positions_only = true;
  return tol;
}

Expected<TeachResult> teach(const task::Scenario& scenario, const Plan& plan, const Profile& profile,
                            const TeachOptions& options) {
  try {
    // A layout the plan cannot reach is said before the session starts, naming the place.
    const auto model = robot::RobotModel::load(world::resolve_urdf_path(scenario));
    const ReachCheck reach = check_plan_reachable(plan, teaching_scenario(scenario, plan), model,
                                                  options.plan_file.empty() ? "plan" : options.plan_file);
    if (!reach.ok) return Error{reach.message};
    Session s(scenario, plan, profile, options);
    return s.run();
  } catch (const std::exception& e) {
    return Error{e.what()};
  }
}

}  // namespace ersa::op
