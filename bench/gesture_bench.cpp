// Gesture recognizer benchmark: confusion matrix at nominal tremor, accuracy against tremor
// level, false gestures in ordinary guiding, and microseconds per sample.
//   gesture_bench [--per-class N] [--guiding-minutes M] [--rate HZ] [--seed S]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ersa/recognizer.hpp"
#include "gesture_generator.hpp"

using ersa::GestureKind;
using ersa::GestureRecognizer;
using ersa::SegmentVerdict;
using ersa::testing::GestureGenerator;
using ersa::testing::GeneratorConfig;

namespace {

constexpr GestureKind kClasses[] = {GestureKind::PinDown, GestureKind::PinUp, GestureKind::TwistCw,
                                    GestureKind::TwistCcw, GestureKind::Circle, GestureKind::Guiding};
constexpr int kN = 6;

int index_of(GestureKind k) {
  for (int i = 0; i < kN; ++i) {
    if (kClasses[i] == k) return i;
  }
  return kN - 1;
}

struct Result {
  int confusion[kN][kN] = {};
  long samples = 0;
  double seconds = 0;
};

bool g_verbose = false;

Result run_trials(int per_class, double tremor_scale, double rate, std::uint64_t seed) {
  Result r;
  GeneratorConfig gc;
  gc.rate_hz = rate;
  gc.tremor_scale = tremor_scale;
  GestureGenerator gen(seed, gc);
  for (int i = 0; i < per_class; ++i) {
    for (int c = 0; c < kN; ++c) {
      const auto traj = gen.gesture(kClasses[c]);
      GestureRecognizer rec;
      std::vector<ersa::GestureEvent> events;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& s : traj.samples) {
        for (auto& e : rec.push(s)) events.push_back(std::move(e));
      }
      for (auto& e : rec.finish()) events.push_back(std::move(e));
      r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.samples += static_cast<long>(traj.samples.size());
      const GestureKind got = ersa::testing::predicted_kind(events);
      r.confusion[c][index_of(got)]++;
      if (g_verbose && got != kClasses[c]) {
        std::printf("  [x%.0f] %s recognized as %s:\n", tremor_scale, std::string(ersa::to_string(kClasses[c])).c_str(),
                    std::string(ersa::to_string(got)).c_str());
        for (const auto& e : events) {
          std::printf("    %s %s %.2f-%.2f s conf %.2f %s\n", std::string(ersa::to_string(e.verdict)).c_str(),
                      std::string(ersa::to_string(e.kind)).c_str(), e.t_start, e.t_end, e.confidence, e.reason.c_str());
          std::printf("      %s\n", ersa::to_json(e)["features"].dump().c_str());
        }
      }
    }
  }
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int per_class = 200;
  double guiding_minutes = 60;
  double rate = 200;
  std::uint64_t seed = 1;
  for (int i = 1; i < argc; i += 2) {
    if (!std::strcmp(argv[i], "--verbose")) {
      g_verbose = true;
      --i;
    } else if (i + 1 >= argc) {
      std::fprintf(stderr, "missing value for %s\n", argv[i]);
      return 2;
    } else if (!std::strcmp(argv[i], "--per-class")) per_class = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--guiding-minutes")) guiding_minutes = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--rate")) rate = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--seed")) seed = std::strtoull(argv[i + 1], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: gesture_bench [--per-class N] [--guiding-minutes M] [--rate HZ] [--seed S]\n");
      return 2;
    }
  }

  std::printf("gesture_bench: %d trials per class, rate %.0f Hz, seed %llu\n\n", per_class, rate,
              static_cast<unsigned long long>(seed));
  const Result nominal = run_trials(per_class, 1.0, rate, seed);
  std::printf("Confusion matrix at nominal tremor (rows: performed, columns: recognized; 'guiding' = no gesture)\n");
  std::printf("%-10s", "");
  for (GestureKind k : kClasses) std::printf("%10s", std::string(ersa::to_string(k)).c_str());
  std::printf("%10s\n", "accuracy");
  for (int i = 0; i < kN; ++i) {
    std::printf("%-10s", std::string(ersa::to_string(kClasses[i])).c_str());
    int total = 0;
    for (int j = 0; j < kN; ++j) {
      std::printf("%10d", nominal.confusion[i][j]);
      total += nominal.confusion[i][j];
    }
    std::printf("%9.1f%%\n", 100.0 * nominal.confusion[i][i] / std::max(total, 1));
  }

  std::printf("\nAccuracy against tremor level (x nominal 0.1-0.3 mm RMS, 8-12 Hz)\n%-8s", "tremor");
  for (GestureKind k : kClasses) std::printf("%10s", std::string(ersa::to_string(k)).c_str());
  std::printf("\n");
  for (double scale : {0.0, 1.0, 2.0, 4.0, 8.0}) {
    const Result r = scale == 1.0 ? nominal : run_trials(per_class / 2, scale, rate, seed + 100);
    std::printf("%-8s", (std::to_string(static_cast<int>(scale)) + "x").c_str());
    for (int i = 0; i < kN; ++i) {
      int total = 0;
      for (int j = 0; j < kN; ++j) total += r.confusion[i][j];
      std::printf("%9.1f%%", 100.0 * r.confusion[i][i] / std::max(total, 1));
    }
    std::printf("\n");
  }

  // Ordinary guiding: false gestures per 10 minutes.
  GeneratorConfig gc;
  gc.rate_hz = rate;
  GestureGenerator gen(seed + 7, gc);
  const auto traj = gen.guiding(guiding_minutes * 60.0);
  GestureRecognizer rec;
  int false_gestures = 0, rejected = 0, segments = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& s : traj.samples) {
    for (const auto& e : rec.push(s)) {
      ++segments;
      if (e.verdict == SegmentVerdict::Gesture) {
        ++false_gestures;
        std::printf("  false %s at %.1f s (confidence %.2f)\n", std::string(ersa::to_string(e.kind)).c_str(), e.t_start,
                    e.confidence);
      }
      if (e.verdict == SegmentVerdict::Rejected) ++rejected;
    }
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double minutes = traj.duration_s() / 60.0;
  std::printf("\nOrdinary guiding: %.1f min, %d segments, %d false gestures (%.2f per 10 min), %d rejected near-gestures\n",
              minutes, segments, false_gestures, 10.0 * false_gestures / minutes, rejected);
  std::printf("\nCost: %.3f us per sample (gesture trials), %.3f us per sample (guiding), %ld + %zu samples\n",
              1e6 * nominal.seconds / nominal.samples, 1e6 * secs / traj.samples.size(), nominal.samples,
              traj.samples.size());
  return 0;
}
