// What a teach session's log says about itself, from its intent annotations: how many of the
// gestures the participant meant were recognized as meant (the real recognizer run on the logged
// joint stream), and how many errors of each type the participant made. Used by `ersa teach`
// (teach.json), the operator tests and the operator benchmark.
#pragma once

#include <map>
#include <string>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ersa/recognizer.hpp"
#include "ersa/session_log.hpp"
#include "robot/robot_model.hpp"

namespace ersa::op {

struct GestureAudit {
  int intended = 0;            // gesture annotations not marked botched
  int recognized = 0;          // of those, recognized as the intended kind
  int botched = 0;             // annotations of deliberately botched gestures
  int botched_recognized = 0;  // of those, recognized anyway
  int false_gestures = 0;      // recognized gestures with no gesture annotation around them
  std::map<std::string, int> confusion;  // "intended->recognized" ("none": nothing recognized)
  double accuracy() const { return intended > 0 ? double(recognized) / intended : 1.0; }
};

// A recognized gesture counts for an annotation when its motion overlaps [t_start - 0.1 s,
// t_end + 0.3 s] (the recognizer's segment includes the settling after the hand's motion).
// `gestures`: those the session's interface used (system.interface).
GestureAudit audit_gestures(const session::SessionLog& log, const robot::RobotModel& model,
                            const Eigen::Isometry3d& X_world_base = Eigen::Isometry3d::Identity(),
                            const RecognizerConfig& config = {}, GestureSet gestures = GestureSet::classic());

// teach.json's "gestures" section.
nlohmann::json to_json(const GestureAudit& audit);

// audit_gestures with the shipped robot model, as teach.json's "gestures" section; a model that
// cannot be loaded gives {"error": message}.
nlohmann::json gesture_audit_json(const session::SessionLog& log, const Eigen::Isometry3d& X_world_base,
                                  const RecognizerConfig& config = {}, GestureSet gestures = GestureSet::classic());

// Error annotations ({"intent": "error", "error": TYPE}) by type.
std::map<std::string, int> logged_errors(const session::SessionLog& log);

// Exact two-sided binomial test: the probability, under X ~ Binomial(n, p), of a count at least
// as far in the tail as k (2 min(P(X <= k), P(X >= k)), capped at 1). Judges error rates.
double binomial_two_sided_p(int k, int n, double p);

}  // namespace ersa::op
