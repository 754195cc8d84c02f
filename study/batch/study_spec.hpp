// The study file (YAML, version 1): what a batch study runs. Format: docs/formats/study.md.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "ersa/expected.hpp"

namespace ersa::batch {

// A per-participant draw of one profile parameter (population "parameter distributions").
struct Distribution {
  std::string kind;            // uniform | normal | choice
  std::vector<double> args;    // uniform: lo, hi; normal: mean, sd; choice: values
  std::optional<double> min;   // clamp after drawing
  std::optional<double> max;
};

struct ProfileSpec {
  std::string name;            // profile name or path, passed to `ersa teach --profile`
  double weight = 1.0;
  // Dotted key inside the profile YAML -> distribution. Non-empty: each participant gets its own
  // profile file (the base profile with these keys drawn from the participant's seed).
  std::map<std::string, Distribution> vary;
};

// One group of a between-groups design: every participant of it runs with these settings.
struct ConditionSpec {
  std::string name;
  // KEY=VALUE overrides of the run configuration (`system.programmer.warn_restore_before_save=false`,
  // passed as --set to teach and run), checked against the declarations at load.
  std::vector<std::pair<std::string, std::string>> set;
  // Fixed values of profile fields (dotted keys as in `vary`), applied after `vary`: YAML scalars
  // as written (a number, or a word such as `loops: demonstrate_twice`).
  std::map<std::string, std::string> profile;
};

struct StudyFile;  // the file as written (its declarations, study_spec.cpp)

struct StudySpec {
  std::shared_ptr<const StudyFile> as_written;
  int version = 1;
  std::string name;
  std::string file;             // the study file as given (for messages)
  std::string dir;              // directory of the study file (relative paths are resolved here)
  std::string scenario;         // absolute path
  std::string scenario_as_written;
  int participants = 0;
  std::uint64_t base_seed = 0;
  std::string assignment = "quota";  // quota | random
  std::vector<ProfileSpec> profiles;
  std::vector<ConditionSpec> conditions;  // empty: one group; else participant p is in conditions[(p-1) % n]
  // design: paired: participants p with the same (p - 1) / n are one simulated person (person()).
  bool paired = false;
  // The simulated person participant p is (1-based): p itself, or (p - 1) / n + 1 when paired.
  int person(int p) const { return paired ? (p - 1) / static_cast<int>(conditions.size()) + 1 : p; }
  std::string profile_dir;       // where `vary` finds base profiles NAME.yaml (absolute; may be empty)
  std::string schedule;          // absolute path or empty (the scenario's own arrivals)
  std::string schedule_as_written;
  std::string test_seed = "shared";  // shared | per_participant
  std::string perception;        // ersa run --perception (empty: its default, the wrist camera)
  std::optional<double> run_time_limit_s;  // ersa run --time-limit (simulated seconds)
  std::string rubric;            // absolute path or empty (built-in default rubric)
  std::string rubric_as_written;
  bool keyframes = true;          // false: ersa teach/run --no-keyframes
  double teach_limit_s = 1800.0;
  double run_limit_s = 900.0;
  // Fault injection for tests (docs/formats/study.md "debug").
  std::vector<int> crash_participants;   // their teach process gets SIGSEGV after crash_after_s
  double crash_after_s = 0.0;
  std::vector<int> hang_participants;    // their teach process is stopped (SIGSTOP): a hang
  // What loads but deserves a word (printed by ersa study): e.g. conditions confounded with
  // profiles by the quota's order.
  std::vector<std::string> warnings;
};

// Loads and checks a study file; errors name file:line:column and the field.
Expected<StudySpec> load_study_file(const std::string& path);

// The study's warnings on `err`, one line each with the command's name in front.
void print_warnings(const StudySpec& s, std::ostream& err, const std::string& command = "ersa study");

// A path of a file relative to the directory `dir` of the file that names it, made absolute.
std::string resolve_path(const std::string& dir, const std::string& p);
// "" when `path` names a regular file, else why not ("no such file: PATH", or the system's reason,
// e.g. a name too long). Never throws: a study file's paths are outside input.
std::string file_problem(const std::string& path);

// "" when KEY is a numeric field of the profile declarations that accepts `value`, else why not
// (used by the study's `vary` and the calibration's parameters).
std::string check_profile_setting(const std::string& key, double value);
std::string check_profile_setting(const std::string& key, const std::string& scalar);

// A variant of a study (a calibration's points and its fitted population): another name,
// participant count and base seed, and `vary` entries set in every profile of the population.
// Paths are written absolute, or relative to `relative_to` when it is given (where the file goes).
struct StudyVariant {
  std::string name;
  int participants = 0;
  std::uint64_t base_seed = 0;
  std::map<std::string, Distribution> vary;
  std::string comment;  // written at the top, one "# " line per line
};
std::string study_variant_yaml(const StudySpec& s, const StudyVariant& v, const std::string& relative_to = {});

// The study with every default filled in and paths resolved, as YAML (written next to results).
std::string resolved_study_yaml(const StudySpec& s);

// Identity of a study for merging shards: FNV-1a over the canonical study (paths as written)
// and the bytes of the scenario, schedule and rubric files. Hex string.
std::string study_fingerprint(const StudySpec& s);

}  // namespace ersa::batch
