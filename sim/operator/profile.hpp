// A participant profile (docs/formats/profile.md): speed, precision, how gestures are made, error
// rates and how the participant notices and recovers. YAML, versioned.
#pragma once

#include <string>

#include "ersa/expected.hpp"
#include "operator/gesture_motion.hpp"

namespace ersa::op {

struct ErrorRates {
  double forget_save = 0.0;    // per save step: the twist is left out
  double wrong_link = 0.0;     // per link: the circle is drawn over the wrong state
  double forget_branch = 0.0;  // per BRANCH step: the button is not pressed
  double botch_gesture = 0.0;  // per gesture attempt: too small to be recognized
};

struct Profile {
  std::string name = "typical";
  double reach_speed_min = 0.25, reach_speed_max = 0.45;  // m/s peak hand speed of a reach
  double pause_min = 0.7, pause_max = 1.1;  // s of rest before and after a gesture (recognizer: >= 0.3 s)
  double think_min = 0.3, think_max = 1.2;  // s before each step
  double hesitation_probability = 0.1;      // a reach stops half-way for a moment
  double position_sd_m = 0.0015;            // where the hand puts the TCP vs where it meant to (per axis)
  GestureStyle gestures;
  ErrorRates errors;
  double notice_probability = 0.9;    // notices a feedback event that contradicts the intent
  bool test_run_after_teaching = true;  // runs the program once more after the last case
  int hint_after_failures = 3;        // asks the researcher after this many failed attempts at a step
  int max_attempts = 8;               // then gives up on the step (the session always ends)
};

Expected<Profile> load_profile_file(const std::string& path);
Expected<Profile> load_profile_string(const std::string& text, const std::string& file_name);
// scenarios/profiles/NAME.yaml under the repository (or NAME as a path when it ends in .yaml).
std::string profile_path(const std::string& name_or_path);

}  // namespace ersa::op
