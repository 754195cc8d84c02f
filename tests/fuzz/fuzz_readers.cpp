// libFuzzer targets for every reader of outside input (docs/reliability.md). One source, one
// binary per reader: ERSA_FUZZ_TARGET names which. A reader may refuse an input (an Error, exit 2
// in the CLI); it may not crash, hang, leak or throw anything else.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <sstream>
#include <string>

#include "ersa/program_history.hpp"
#include "ersa/program_json.hpp"
#include "ersa/session_log.hpp"
#include "ersa/validator.hpp"

#if defined(ERSA_FUZZ_YAML)
#include "batch/study_spec.hpp"
#include "operator/plan.hpp"
#include "operator/profile.hpp"
#include "study/configuration.hpp"
#include "study/pacu.hpp"
#include "study/schedule.hpp"
#include "cell/motion_record.hpp"
#include "train/protocol.hpp"
#include "task/scenario_yaml.hpp"
#endif

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>

namespace {

[[maybe_unused]] void fuzz_program(const std::string& text) {
  auto p = ersa::parse_program_json(text, "fuzz.json");
  if (!p) return;
  const auto diagnostics = ersa::validate(*p);
  // A valid program writes back and reads again (the writer must not produce what the reader
  // refuses). An invalid one may not: an initial state that does not exist is written as "".
  if (ersa::has_errors(diagnostics)) return;
  auto again = ersa::parse_program_json(ersa::program_to_json(*p), "again.json");
  if (!again) {
    std::fprintf(stderr, "round trip refused: %s\n", again.error().message.c_str());
    std::abort();
  }
}

[[maybe_unused]] void fuzz_session(const std::string& text) {
  std::istringstream in(text);
  auto log = ersa::session::read_session(in, "fuzz.jsonl", {.tolerate_truncated_last_line = true});
  if (!log) return;
  // Copies and writes back what was kept (the copy of deep extra fields once overflowed the stack).
  const ersa::session::SessionLog copy = *log;
  std::ostringstream out;
  try {
    ersa::session::SessionWriter w(out, copy.header);
    for (const auto& s : copy.samples) w.write(s);
  } catch (const std::invalid_argument&) {
  }
}

#if defined(ERSA_FUZZ_YAML)
// The YAML readers that go through a file name (study files name other files): a temporary file.
[[maybe_unused]] std::string temp_file(const std::string& text, const char* suffix) {
  static std::string path = "/tmp/ersa_fuzz_" + std::to_string(::getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  return path;
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
#if ERSA_FUZZ_TARGET == 1
  fuzz_program(text);
#elif ERSA_FUZZ_TARGET == 2
  fuzz_session(text);
#elif ERSA_FUZZ_TARGET == 3
  (void)study::load_run_configuration_string(text, "fuzz.yaml");  // scenario + system section
#elif ERSA_FUZZ_TARGET == 4
  (void)ersa::op::load_plan_string(text, "fuzz_plan.yaml");
#elif ERSA_FUZZ_TARGET == 5
  (void)ersa::op::load_profile_string(text, "fuzz_profile.yaml");
#elif ERSA_FUZZ_TARGET == 6
  {
    task::Scenario s;
    (void)study::apply_schedule_string(s, text, "fuzz_schedule.yaml");
  }
#elif ERSA_FUZZ_TARGET == 7
  (void)study::load_rubric_string(text, "fuzz_rubric.yaml");
#elif ERSA_FUZZ_TARGET == 8
  (void)ersa::batch::load_study_file(temp_file(text, "_study.yaml"));
#elif ERSA_FUZZ_TARGET == 9
  {
    std::int64_t last_seq = 0;  // a connection's messages: one per line
    std::size_t start = 0;
    while (start <= text.size()) {
      const std::size_t end = std::min(text.find('\n', start), text.size());
      (void)ersa::train::parse_client_message(std::string_view(text).substr(start, end - start), last_seq);
      start = end + 1;
    }
  }
#elif ERSA_FUZZ_TARGET == 10
  if (auto m = ersa::cell::parse_motion(text, "fuzz_motion.jsonl"); m) (void)m->at(0.5 * m->duration());
#elif ERSA_FUZZ_TARGET == 11
  if (auto h = ersa::parse_program_history(text, "fuzz_programs.jsonl"); h && !h->empty())
    (void)ersa::version_at(*h, 0.5 * (h->front().t + h->back().t));
#else
#error "ERSA_FUZZ_TARGET"
#endif
  return 0;
}
