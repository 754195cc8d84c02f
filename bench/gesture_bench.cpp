// Gesture recognizer benchmark: confusion matrix at nominal tremor (the paper's five gestures and
// the four interface gestures, all on), the paper's five with only them on (the interface
// gestures must cost them nothing), accuracy against tremor level, accuracy per velocity profile
// and per rest before the next motion (with a confusion matrix), at the edges of the documented
// limits, the latency from a gesture's end to its recognition, false gestures in ordinary
// guiding, and microseconds per sample.
//   gesture_bench [--per-class N] [--guiding-minutes M] [--rate HZ] [--seed S] [--recognizer JSON]
//                 [--gestures all|classic] [--verbose]
#include <algorithm>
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
using ersa::testing::GestureOptions;
using ersa::testing::Profile;
using ersa::testing::Edge;

namespace {

// The paper's five first (the profile and edge sections use only them), then the interface
// gestures, then one guiding action.
constexpr GestureKind kClasses[] = {GestureKind::PinDown, GestureKind::PinUp,     GestureKind::TwistCw,
                                    GestureKind::TwistCcw, GestureKind::Circle,   GestureKind::Point,
                                    GestureKind::LiftTwice, GestureKind::TapTwice, GestureKind::Wiggle,
                                    GestureKind::Guiding};
constexpr int kN = 10;
constexpr int kPaperClasses = 5;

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
  std::vector<double> latency;  // t_detected - end of the performed gesture, recognized ones
  void add(const Result& o) {
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) confusion[i][j] += o.confusion[i][j];
    samples += o.samples;
    seconds += o.seconds;
    latency.insert(latency.end(), o.latency.begin(), o.latency.end());
  }
  double accuracy(int i) const {
    int total = 0;
    for (int j = 0; j < kN; ++j) total += confusion[i][j];
    return 100.0 * confusion[i][i] / std::max(total, 1);
  }
};

void print_confusion(const Result& r) {
  std::printf("%-10s", "");
  for (GestureKind k : kClasses) std::printf("%11s", std::string(ersa::to_string(k)).c_str());
  std::printf("%10s\n", "accuracy");
  for (int i = 0; i < kN; ++i) {
    int total = 0;
    for (int j = 0; j < kN; ++j) total += r.confusion[i][j];
    if (total == 0) continue;
    std::printf("%-10s", std::string(ersa::to_string(kClasses[i])).c_str());
    for (int j = 0; j < kN; ++j) std::printf("%11d", r.confusion[i][j]);
    std::printf("%9.1f%%\n", r.accuracy(i));
  }
}

void print_accuracy_row(const std::string& label, const Result& r, int classes) {
  std::printf("%-24s", label.c_str());
  for (int i = 0; i < classes; ++i) std::printf("%9.1f%%", r.accuracy(i));
  std::printf("\n");
}

void print_accuracy_header(const char* first, int classes) {
  std::printf("%-24s", first);
  for (int i = 0; i < classes; ++i) std::printf("%10s", std::string(ersa::to_string(kClasses[i])).c_str());
  std::printf("\n");
}

std::string latency_text(std::vector<double> v) {
  if (v.empty()) return "no recognized gestures";
  std::sort(v.begin(), v.end());
  const double median = v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  char buf[128];
  std::snprintf(buf, sizeof buf, "median %.3f s, p95 %.3f s, max %.3f s (n=%zu)", median, v[static_cast<size_t>(0.95 * (v.size() - 1))],
                v.back(), v.size());
  return buf;
}

bool g_verbose = false;
ersa::RecognizerConfig g_config;  // --recognizer '{"key": value, ...}' overrides the defaults
ersa::GestureSet g_gestures = ersa::GestureSet::all();  // --gestures classic: the paper's five only

// classes: the first `classes` entries of kClasses (5: the paper's gestures only), and guiding;
// gestures: what the recognizer classifies.
Result run_trials(int per_class, double tremor_scale, double rate, std::uint64_t seed, const GestureOptions* options = nullptr,
                  int classes = kN, ersa::GestureSet gestures = g_gestures) {
  Result r;
  GeneratorConfig gc;
  gc.rate_hz = rate;
  gc.tremor_scale = tremor_scale;
  GestureGenerator gen(seed, gc);
  for (int i = 0; i < per_class; ++i) {
    for (int c = 0; c < kN; ++c) {
      if (c >= classes && kClasses[c] != GestureKind::Guiding) continue;
      if (kClasses[c] != GestureKind::Guiding && !gestures.has(kClasses[c])) continue;
      if (classes <= kPaperClasses && kClasses[c] == GestureKind::Guiding) continue;
      const auto traj = options ? gen.gesture(kClasses[c], *options) : gen.gesture(kClasses[c]);
      GestureRecognizer rec(g_config, gestures);
      std::vector<ersa::GestureEvent> events;
      const auto t0 = std::chrono::steady_clock::now();
      for (const auto& s : traj.samples) {
        for (auto& e : rec.push(s)) events.push_back(std::move(e));
      }
      for (auto& e : rec.finish()) events.push_back(std::move(e));
      r.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      r.samples += static_cast<long>(traj.samples.size());
      // The recognition: the first accepted gesture; a trial counts as correct when exactly one
      // gesture was accepted and it is the performed one.
      const GestureKind got = ersa::testing::predicted_kind(events);
      r.confusion[c][index_of(got)]++;
      if (got == kClasses[c] && got != GestureKind::Guiding && !traj.labels.empty()) {
        for (const auto& e : events) {
          if (e.verdict == SegmentVerdict::Gesture) r.latency.push_back(e.t_detected - traj.labels.front().t_end);
        }
      }
      if (g_verbose && got != kClasses[c]) {
        std::printf("  [x%.0f %s %s rest %.2f] %s recognized as %s:\n", tremor_scale,
                    options ? ersa::testing::to_string(options->profile) : "default",
                    options ? ersa::testing::to_string(options->edge) : "-", options ? options->rest_after_s : -1.0,
                    std::string(ersa::to_string(kClasses[c])).c_str(), std::string(ersa::to_string(got)).c_str());
        for (const auto& l : traj.labels)
          std::printf("    label %s %.2f-%.2f s\n", std::string(ersa::to_string(l.kind)).c_str(), l.t_start, l.t_end);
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
    else if (!std::strcmp(argv[i], "--gestures")) {
      if (!std::strcmp(argv[i + 1], "all")) g_gestures = ersa::GestureSet::all();
      else if (!std::strcmp(argv[i + 1], "classic")) g_gestures = ersa::GestureSet::classic();
      else {
        std::fprintf(stderr, "--gestures: all or classic, not %s\n", argv[i + 1]);
        return 2;
      }
    }
    else if (!std::strcmp(argv[i], "--recognizer")) {
      // e.g. the velocity filter alone ends a gesture: '{"end_rest_duration_s": 10, "merge_max_pause_s": 0}'
      auto c = ersa::recognizer_config_from_json(nlohmann::json::parse(argv[i + 1]));
      if (!c) {
        std::fprintf(stderr, "%s\n", c.error().message.c_str());
        return 2;
      }
      g_config = *c;
    }
    else {
      std::fprintf(stderr, "usage: gesture_bench [--per-class N] [--guiding-minutes M] [--rate HZ] [--seed S] [--recognizer JSON] "
                           "[--gestures all|classic] [--verbose]\n");
      return 2;
    }
  }

  std::printf("gesture_bench: %d trials per class, rate %.0f Hz, seed %llu\n\n", per_class, rate,
              static_cast<unsigned long long>(seed));
  const Result nominal = run_trials(per_class, 1.0, rate, seed);
  std::printf("Confusion matrix at nominal tremor, %s on (rows: performed, columns: recognized; 'guiding' = no gesture)\n",
              g_gestures == ersa::GestureSet::all() ? "all nine gestures" : "the paper's five gestures");
  print_confusion(nominal);
  if (!(g_gestures == ersa::GestureSet::classic())) {
    // The same trials (same seed) with only the paper's five on: the interface gestures' cost.
    const Result classic = run_trials(per_class, 1.0, rate, seed, nullptr, kPaperClasses, ersa::GestureSet::classic());
    const Result all_paper = run_trials(per_class, 1.0, rate, seed, nullptr, kPaperClasses, g_gestures);
    std::printf("\nThe paper's five, same trials: with only them on / with all nine on\n");
    print_accuracy_header("gestures on", kPaperClasses);
    print_accuracy_row("paper's five", classic, kPaperClasses);
    print_accuracy_row("all nine", all_paper, kPaperClasses);
  }

  std::printf("\nAccuracy against tremor level (x nominal 0.1-0.3 mm RMS, 8-12 Hz)\n%-8s", "tremor");
  for (GestureKind k : kClasses)
    if (k == GestureKind::Guiding || g_gestures.has(k)) std::printf("%11s", std::string(ersa::to_string(k)).c_str());
  std::printf("\n");
  for (double scale : {0.0, 1.0, 2.0, 4.0, 8.0}) {
    const Result r = scale == 1.0 ? nominal : run_trials(per_class / 2, scale, rate, seed + 100);
    std::printf("%-8s", (std::to_string(static_cast<int>(scale)) + "x").c_str());
    for (int i = 0; i < kN; ++i) {
      if (kClasses[i] != GestureKind::Guiding && !g_gestures.has(kClasses[i])) continue;
      int total = 0;
      for (int j = 0; j < kN; ++j) total += r.confusion[i][j];
      std::printf("%10.1f%%", 100.0 * r.confusion[i][i] / std::max(total, 1));
    }
    std::printf("\n");
  }
  std::printf("Latency at nominal tremor (min-jerk, standstill after): %s\n", latency_text(nominal.latency).c_str());

  // Velocity profiles x rest before the next motion (a reach of >= 5 cm with the same profile).
  const int per_cell = std::max(1, per_class / 5);
  const double rests[] = {0.3, 0.45, 0.6, 0.9, 1.2};
  std::printf("\nAccuracy per velocity profile and rest before the next motion (%d trials per class and cell, nominal tremor)\n",
              per_cell);
  print_accuracy_header("profile / rest", 5);
  Result all_shapes;
  Result per_rest[5];
  int cell = 0;
  for (Profile prof : ersa::testing::kProfiles) {
    Result per_profile;
    for (int ri = 0; ri < 5; ++ri) {
      GestureOptions o;
      o.profile = prof;
      o.rest_after_s = rests[ri];
      const Result r = run_trials(per_cell, 1.0, rate, seed + 1000 + cell++, &o, 5);
      char label[64];
      std::snprintf(label, sizeof label, "%s %.2f s", ersa::testing::to_string(prof), rests[ri]);
      print_accuracy_row(label, r, 5);
      per_profile.add(r);
      per_rest[ri].add(r);
    }
    print_accuracy_row(std::string(ersa::testing::to_string(prof)) + " (all rests)", per_profile, 5);
    std::printf("%-24s  latency %s\n", "", latency_text(per_profile.latency).c_str());
    all_shapes.add(per_profile);
  }
  for (int ri = 0; ri < 5; ++ri) {
    char label[64];
    std::snprintf(label, sizeof label, "rest %.2f s (all)", rests[ri]);
    print_accuracy_row(label, per_rest[ri], 5);
  }
  std::printf("\nConfusion matrix over all profiles and rests\n");
  print_confusion(all_shapes);
  std::printf("Latency (gesture end to recognition): %s\n", latency_text(all_shapes.latency).c_str());

  // Edges of the documented limits, 10 % inside, with the shortest rest (0.3 s) before the next motion.
  std::printf("\nAccuracy at the edges of the documented limits (rest 0.3 s, %d trials per class and cell)\n", per_cell);
  print_accuracy_header("edge / profile", 5);
  Result all_edges;
  for (Edge edge : ersa::testing::kEdges) {
    for (Profile prof : ersa::testing::kProfiles) {
      GestureOptions o;
      o.profile = prof;
      o.edge = edge;
      o.rest_after_s = 0.3;
      const Result r = run_trials(per_cell, 1.0, rate, seed + 2000 + cell++, &o, 5);
      print_accuracy_row(std::string(ersa::testing::to_string(edge)) + " " + ersa::testing::to_string(prof), r, 5);
      all_edges.add(r);
    }
  }
  std::printf("\nConfusion matrix over all edges\n");
  print_confusion(all_edges);
  std::printf("Latency at the edges: %s\n", latency_text(all_edges.latency).c_str());

  // Ordinary guiding: false gestures per 10 minutes.
  GeneratorConfig gc;
  gc.rate_hz = rate;
  GestureGenerator gen(seed + 7, gc);
  const auto traj = gen.guiding(guiding_minutes * 60.0);
  GestureRecognizer rec(g_config, g_gestures);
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
