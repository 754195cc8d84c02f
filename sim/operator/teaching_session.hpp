// The virtual operator's teaching session (virtual_operator.hpp's teach()): one simulated
// participant in the cell, from the plan's home to the test run after teaching. Internal to
// sim/operator; its members are defined by concern in
//   teaching_session.cpp  the streams, the hand and the cell as the participant sees it
//   teaching_steps.cpp    one plan step, loops demonstrated twice, a lost object regrasped
//   teaching_repairs.cpp  questions to the researcher, rewinds, the test run and its repairs
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cell/cameras.hpp"
#include "cell/motion_recorder.hpp"
#include "cell/world_scene.hpp"
#include "ersa/session_log.hpp"
#include "operator/arrival_rectangle.hpp"
#include "operator/diagnosis.hpp"
#include "operator/gesture_motion.hpp"
#include "operator/guiding_driver.hpp"
#include "operator/hand.hpp"
#include "operator/hand_path.hpp"
#include "operator/plan.hpp"
#include "operator/plan_places.hpp"
#include "operator/profile.hpp"
#include "operator/random.hpp"
#include "operator/researcher_cell.hpp"
#include "operator/session_cell.hpp"
#include "operator/virtual_operator.hpp"
#include "render/renderer.hpp"

namespace ersa::op {

// The participant's natural gripper heading: turned by pi about world z from the reference's,
// which keeps the last joint mid-range (docs/operator.md); a parallel gripper grasps the same.
constexpr double kHeading = M_PI;
constexpr double kRegraspClearRadius_m = 0.05;  // objects this near the case object's place are taken away before it is put back

inline std::optional<GestureKind> gesture_of(Action a) {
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

class TeachingSession {
 public:
  TeachingSession(const task::Scenario& scenario, const Plan& plan, const Profile& profile, const TeachOptions& opt);

  TeachResult run();

 private:
  // ---------------------------------------------------------------- streams and the hand
  void on_sample(const world::World& w);
  void heard(const FeedbackEvent& e);
  void annotate(double t0, double t1, const std::string& intent, nlohmann::json data);
  void keyframe(const std::string& code);

  HandPath new_path();
  void run(const HandPath& path);
  void hands_off(double seconds);
  double pause() { return rng_.uniform(prof_.speed.pause[0], prof_.speed.pause[1]); }

  // Guides the TCP to p with the gripper heading yaw (precision noise of the profile).
  void guide_to(const Eigen::Vector3d& p_goal, double yaw);

  // Back to an earlier state's place after undos: a person lifts what the arm holds out of the
  // container (and clear of the table's objects) before moving it sideways, and lowers it at the
  // place, rather than dragging it through the rim.
  void guide_back_to(const Eigen::Vector3d& p_goal, double yaw);

  void gesture(GestureKind kind, const Eigen::Vector3d& circle_center, bool botch, const std::string& label, bool confuse = false);

  // Gives a keypad command: its button, or the gesture the interface gives it by (well made).
  void press(CommandKind command, const std::string& why);
  // The gesture the participant makes for a plan action in this interface (empty: a button).
  std::optional<GestureKind> gesture_for(Action a) const;

  // ---------------------------------------------------------------- the cell as the participant sees it
  struct SeenObject {
    std::string cls;
    Eigen::Isometry3d X;
  };
  const ::task::Scenario& scenario() const { return cell_.task->scenario(); }
  const world::FixtureConfig& area() const { return scenario().arrival_area(); }
  // The top of the highest container: what a held object is lifted over before it moves sideways.
  double highest_rim() const;
  // A point in the arrival rectangle's own frame (turned by its yaw), as |x|, |y| from its centre.
  Eigen::Vector2d rectangle_local_abs(const Eigen::Vector3d& p) const { return op::rectangle_local_abs(area(), p); }
  // Where the participant takes an object to be "in the rectangle" (its centre inside the outline).
  bool inside_rectangle(const Eigen::Vector3d& p) const { return op::inside_rectangle(area(), p); }
  std::optional<SeenObject> object_in_rectangle() const;
  bool wait_for_object(double timeout);
  double folded_yaw(const SeenObject& o) const;
  // A place below a container's rim: the participant puts the held object into it (a dip).
  const world::FixtureConfig* dip_into(const PlaceRef& p) const;
  bool is_dip(const PlaceRef& p) const { return dip_into(p) != nullptr; }
  // After a dip into `c`: the held object's centre not over the container's inner footprint or, when
  // its role dips into `c` (dip_and_return), its bottom not the role's depth below the rim (the
  // task checker's criterion); or nothing held.
  bool dip_missed(const world::FixtureConfig& c) const;
  Eigen::Vector3d resolve(const PlaceRef& p) const { return resolve_place(p, scenario(), object_); }

  void start_at_home();

  // ---------------------------------------------------------------- checking what was heard
  static const FeedbackEvent* find(const std::vector<FeedbackEvent>& ev, FeedbackKind k, const std::string& code = {});
  static const FeedbackEvent* find_applied(const std::vector<FeedbackEvent>& ev, CommandKind k);
  // The input an applied transition (or a pending branch) requires, and the state it reached.
  static std::string input_of(const FeedbackEvent& e);
  static std::string reached_of(const FeedbackEvent& e);
  bool notices() { return rng_.chance(prof_.recovery.notice_probability); }
  bool notices(double p) { return rng_.chance(p); }
  bool draw_error(const char* type, double p);
  // BRANCH perceives from where the arm is: go back to where it should have been pressed (a
  // forgotten one), else to where the current state was reached (pressed anywhere else the camera
  // sees something else), press it, and let the step guide to its target again.
  void repair_forgotten_branch();
  void undo(const std::string& why);

  // ---------------------------------------------------------------- one plan step
  StepOutcome do_step(const PlanCase& pc, int j, bool allow_errors);

  // ---------------------------------------------------------------- loops demonstrated twice
  // Instead of the link at step j: the researcher occupies the demonstration crosses, the
  // participant teaches the loop body once more (the link's `demonstrate` steps, where the second
  // iteration goes) and presses LOOP; the programmer rolls the two iterations into the loop the
  // link would have closed. A demonstration the programmer does not take as a loop (a botched or
  // imprecise one: LOOP is refused) is undone and made again; after kDemonstrations the participant
  // links as the plan says. No wrong link is possible on this path.
  static constexpr int kDemonstrations = 2;
  StepOutcome demonstrate_loop(const PlanCase& pc, int j, bool allow_errors);
  // How many crosses the second iteration went on: its last cross place against the last cross
  // place before the link.
  static int demonstration_cross_shift(const PlanCase& pc, int j);
  // The marks fixture the plan's setup lists refer to (the crosses of the study).
  const world::FixtureConfig& setup_marks() const { return scenario().fixture(plan_.setup_marks); }
  bool on_cross(const world::ObjectState& o, int k) const { return on_mark(*cell_.world, setup_marks(), o, k); }
  void occupy_demonstration_crosses() { occupy_marks(*cell_.world, setup_marks(), plan_.demonstration_crosses, stats_.notes); }
  void clear_demonstration_crosses() { clear_marks(*cell_.world, setup_marks(), plan_.demonstration_crosses); }

  // After a rewind the world must match the state teaching resumes in. Undos move the robot and
  // replay the gripper, not what fell: a state reached with the gripper closed on the case's object
  // can be resumed with the gripper closed on nothing (the object was let go later, e.g. by a
  // restore whose save was forgotten, or put down by the undo of another case's grasp), open (an
  // undo's move failed, which leaves the tool as it is) or holding another case's object (the undo
  // of that case's grasp could not move back). Then the
  // participant undoes on to before the case's grasp, the researcher puts an object of the case's
  // class back where the case's object lay (and takes the lost one away), and teaching goes on
  // from the grasp. `j` is the plan step teaching resumes at; it becomes the grasp step.
  void regrasp_if_lost(const PlanCase& pc, int& j);
  // What no longer exists is forgotten (the plan labels of states undone).
  void forget_undone_states();

  // Undo back to just before the save step of this case, guide back to where that state was
  // reached, and teach on from the save.
  int rewind_to_save(const PlanCase& pc);

  // ---------------------------------------------------------------- the researcher and repairs
  // The participant asks; the researcher diagnoses the program taught so far against the task
  // (operator/diagnosis.hpp) and says the next correct action. Counted by kind.
  Diagnosis ask_researcher(const std::string& why);
  // The hint says to do what the participant is trying (at step j of case pc, or the BRANCH just
  // before it): go on with the step, now without an injected error.
  bool hint_confirms_step(const Diagnosis& d, const PlanCase& pc, int j) const;
  std::string label_of(const std::string& state) const;
  // Undo back to where the diagnosis points, forget what was undone, guide the arm back to where
  // that state was taught, and say where in the plan teaching goes on (resume_).
  bool rewind(const Diagnosis& first);

  // The researcher resets the marks before a case is taught again (researcher_cell.hpp).
  void reset_crosses();

  // No object arrives: the researcher takes what was knocked to the rectangle's edge away.
  bool clear_rectangle_edge() { return clear_area_edge(*cell_.world, area(), stats_.notes); }
  void take_away_from_rectangle(const std::string& keep) { take_away_from_area(*cell_.world, area(), keep, stats_.notes); }

  // No object arrives (the attendant's list is used up): the researcher puts one of class `cls` in
  // the middle of the rectangle, turned with it.
  bool put_into_rectangle(const std::string& cls);

  // Teaches the plan from case c, step j (resumed: the program is already where that step goes).
  bool teach_from(int c, int j, bool resumed);
  void give_up(const std::string& why);

  CaseOutcome teach_case(int ci, int j0, bool resumed);

  // The test run after teaching: the run's feedback only (a run error warning and its message).
  // Returns the failure message, empty when the run did not fail.
  std::string final_test_run();

  // The participant's own reading of a failed run: "restore of pose variable k which is not set"
  // in the state where the run stopped means the save of that case was forgotten; undo back to the
  // state the save belongs after. Anything else: ask the researcher.
  bool self_diagnose(const std::string& message, Diagnosis& d) const;

  // Test, and while the test run fails and the participant notices: look at the feedback (or ask),
  // undo back, re-teach, test again; within max_repairs, then give up.
  void test_and_repair();

  const Plan& plan_;
  Profile prof_;
  TeachOptions opt_;
  Rng rng_, err_rng_;
  Rng ask_rng_;  // questions only: drawn only when ask_probability > 0, so other streams stay aligned
  Hand hand_;        // before cell_: the live port's callback lets go of it
  SessionCell cell_;  // world, task, ports, perception, programming session
  std::shared_ptr<render::Renderer> renderer_;  // keyframes: made at the first one
  std::unique_ptr<cell::WorldScene> scene_;
  std::unique_ptr<cell::CellCamera> study_;
  GestureLimits gesture_limits_{};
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

}  // namespace ersa::op
