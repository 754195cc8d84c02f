// Wall time per stage of a session, for bench/session_bench. Off unless enabled on the thread;
// then each Scope adds its time to its stage, and a nested scope pauses the one around it, so
// the stages are exclusive and add up to the time spent inside any scope. Header-only and
// dependency-free (std only) so that every part can mark its stages.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>

namespace ersa::stage {

enum class Stage : int { Physics, Controllers, Operator, Recognizer, Programmer, Render, Perception, Logging, Count };

inline const char* name(Stage s) {
  static const char* const names[] = {"physics", "controllers", "operator hand", "recognizer", "programmer",
                                      "render",  "perception",  "logging"};
  return names[static_cast<int>(s)];
}

struct Clock {
  using Time = std::chrono::steady_clock::time_point;
  bool enabled = false;
  std::array<double, static_cast<std::size_t>(Stage::Count)> seconds{};
  std::array<int, 32> stack{};
  int depth = 0;
  Time last{};

  void reset() {
    seconds.fill(0.0);
    depth = 0;
  }
  void enter(Stage s) {
    const Time now = std::chrono::steady_clock::now();
    if (depth > 0) seconds[static_cast<std::size_t>(stack[static_cast<std::size_t>(depth - 1)])] += std::chrono::duration<double>(now - last).count();
    if (depth < static_cast<int>(stack.size())) stack[static_cast<std::size_t>(depth)] = static_cast<int>(s);
    ++depth;
    last = now;
  }
  void leave() {
    const Time now = std::chrono::steady_clock::now();
    if (depth > 0 && depth <= static_cast<int>(stack.size()))
      seconds[static_cast<std::size_t>(stack[static_cast<std::size_t>(depth - 1)])] += std::chrono::duration<double>(now - last).count();
    if (depth > 0) --depth;
    last = now;
  }
};

inline Clock& clock() {
  thread_local Clock c;
  return c;
}

class Scope {
 public:
  explicit Scope(Stage s) : on_(clock().enabled) {
    if (on_) clock().enter(s);
  }
  ~Scope() {
    if (on_) clock().leave();
  }
  Scope(const Scope&) = delete;
  Scope& operator=(const Scope&) = delete;

 private:
  bool on_;
};

}  // namespace ersa::stage
