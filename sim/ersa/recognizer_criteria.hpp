// Internal to the recognizer (recognizer.cpp, recognizer_classify.cpp): one test of a segment
// against a limit, and how a list of them becomes a verdict, a confidence and a near-miss reason.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "ersa/recognizer.hpp"

namespace ersa::recognizer_detail {

inline constexpr double kPi = 3.14159265358979323846;

enum class Unit { Metre, Radian, Second, Ratio, Count };

// One test of a segment against a limit: value >= limit (is_min) or value <= limit.
struct Criterion {
  const char* what;
  double value;
  double limit;
  bool is_min;
  Unit unit;
};

inline std::string format_value(double v, Unit u) {
  char buf[64];
  switch (u) {
    case Unit::Metre: std::snprintf(buf, sizeof buf, "%.1f mm", v * 1000.0); break;
    case Unit::Radian: std::snprintf(buf, sizeof buf, "%.0f deg", v * 180.0 / kPi); break;
    case Unit::Second: std::snprintf(buf, sizeof buf, "%.2f s", v); break;
    case Unit::Ratio: std::snprintf(buf, sizeof buf, "%.2f", v); break;
    case Unit::Count: std::snprintf(buf, sizeof buf, "%.0f", v); break;
  }
  return buf;
}

struct Evaluation {
  bool pass = true;
  bool near = true;
  double confidence = 1.0;
  std::string failures;
};

inline Evaluation evaluate(const std::vector<Criterion>& cs, const RecognizerConfig& c) {
  Evaluation e;
  double min_margin = 1.0;
  for (const Criterion& k : cs) {
    const double v = std::isfinite(k.value) ? k.value : 1e300;
    const bool ok = k.is_min ? v >= k.limit : v <= k.limit;
    const bool near = k.is_min ? v >= c.near_min_factor * k.limit : v <= c.near_max_factor * k.limit;
    const double scale = std::max(std::abs(k.limit), 1e-12);
    const double margin = k.is_min ? (v - k.limit) / scale : (k.limit - v) / scale;
    min_margin = std::min(min_margin, std::clamp(margin, -1.0, 1.0));
    if (!ok) {
      e.pass = false;
      if (!e.failures.empty()) e.failures += "; ";
      e.failures += std::string(k.what) + " " + format_value(v, k.unit) + (k.is_min ? " below minimum " : " above maximum ") +
                    format_value(k.limit, k.unit);
    }
    e.near = e.near && near;
  }
  e.confidence = std::clamp(0.5 + 0.5 * min_margin, 0.0, 1.0);
  if (!e.pass) e.confidence = std::min(e.confidence, std::nextafter(0.5, 0.0));  // a failed check stays below 0.5
  return e;
}

// A gesture's criteria, evaluated.
struct Candidate {
  GestureKind kind;
  Evaluation eval;
};

inline double ratio(double num, double den) { return den > 1e-9 ? num / den : (num > 0 ? 1e300 : 0.0); }

}  // namespace ersa::recognizer_detail
