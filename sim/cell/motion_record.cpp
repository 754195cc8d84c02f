#include "cell/motion_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace ersa::cell {
namespace {

using nlohmann::json;

// A checked reader of one line's fields: every failure names the source, the line and the field.
struct LineReader {
  const std::string& source;
  int line;
  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error(source + ":" + std::to_string(line) + ": " + field + ": " + what);
  }
  const json& field(const json& j, const char* name) const {
    const auto it = j.find(name);
    if (it == j.end()) fail(name, "missing");
    return *it;
  }
  double number(const json& v, const std::string& name) const {
    if (!v.is_number()) fail(name, "expected a number, got " + std::string(v.type_name()));
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(name, "not finite");
    return x;
  }
  int integer(const json& v, const std::string& name) const {
    if (!v.is_number_integer()) fail(name, "expected an integer, got " + std::string(v.type_name()));
    const auto x = v.get<std::int64_t>();
    if (x < 0 || x > 1'000'000'000) fail(name, "out of range [0, 1e9]: " + std::to_string(x));
    return int(x);
  }
  const json& array(const json& v, const std::string& name, std::size_t min, std::size_t max) const {
    if (!v.is_array()) fail(name, "expected an array, got " + std::string(v.type_name()));
    if (v.size() < min || v.size() > max)
      fail(name, "expected " + (min == max ? std::to_string(min) : std::to_string(min) + "-" + std::to_string(max)) +
                     " entries, got " + std::to_string(v.size()));
    return v;
  }
  std::vector<std::string> names(const json& v, const std::string& name) const {
    std::vector<std::string> out;
    for (const auto& e : array(v, name, 1, 1000)) {
      if (!e.is_string() || e.get<std::string>().empty()) fail(name, "expected non-empty strings");
      out.push_back(e.get<std::string>());
    }
    return out;
  }
};

}  // namespace

const MotionFrame& MotionRecording::at(double t) const {
  if (frames.empty()) throw std::logic_error("MotionRecording::at on an empty recording");
  auto it = std::upper_bound(frames.begin(), frames.end(), t, [](double x, const MotionFrame& f) { return x < f.t; });
  return it == frames.begin() ? frames.front() : *std::prev(it);
}

Expected<MotionRecording> parse_motion(const std::string& text, const std::string& source) {
  MotionRecording rec;
  std::istringstream in(text);
  std::string s;
  int line = 0;
  try {
    while (std::getline(in, s)) {
      ++line;
      if (s.empty()) continue;
      LineReader r{source, line};
      json j;
      try {
        j = json::parse(s);
      } catch (const json::exception& e) {
        r.fail("line", std::string("not JSON: ") + e.what());
      }
      if (!j.is_object()) r.fail("line", "expected an object");
      if (line == 1) {
        if (!j.contains("type") || j["type"] != "header") r.fail("type", "the first line must be the header (\"type\": \"header\")");
        const json& v = r.field(j, "version");
        if (!v.is_number_integer() || v.get<std::int64_t>() != kMotionFormatVersion)
          r.fail("version", "expected " + std::to_string(kMotionFormatVersion) + ", got " + v.dump());
        rec.rate_hz = r.number(r.field(j, "rate_hz"), "rate_hz");
        if (!(rec.rate_hz > 0 && rec.rate_hz <= 1000)) r.fail("rate_hz", "out of range (0, 1000]");
        rec.joints = r.names(r.field(j, "joints"), "joints");
        if (rec.joints.size() != 7) r.fail("joints", "expected the 7 arm joints, got " + std::to_string(rec.joints.size()));
        rec.classes = r.names(r.field(j, "classes"), "classes");
        continue;
      }
      if (rec.frames.size() >= kMaxMotionFrames) r.fail("line", "more than " + std::to_string(kMaxMotionFrames) + " frames");
      MotionFrame f;
      f.t = r.number(r.field(j, "t"), "t");
      if (!rec.frames.empty() && f.t <= rec.frames.back().t)
        r.fail("t", "not after the previous frame's (" + std::to_string(rec.frames.back().t) + " s)");
      const json& q = r.array(r.field(j, "q"), "q", 7, 7);
      for (int i = 0; i < 7; ++i) f.q[i] = r.number(q[std::size_t(i)], "q[" + std::to_string(i) + "]");
      f.finger = r.number(r.field(j, "finger"), "finger");
      if (f.finger < 0 || f.finger > 0.2) r.fail("finger", "out of range [0, 0.2] m");
      const json& objects = r.array(r.field(j, "objects"), "objects", 0, kMaxRecordedObjects);
      for (std::size_t k = 0; k < objects.size(); ++k) {
        const std::string name = "objects[" + std::to_string(k) + "]";
        const json& o = r.array(objects[k], name, 9, 9);
        RecordedObject ro;
        ro.id = r.integer(o[0], name + "[0] (id)");
        ro.class_index = r.integer(o[1], name + "[1] (class)");
        if (std::size_t(ro.class_index) >= rec.classes.size())
          r.fail(name + "[1] (class)", "no class " + std::to_string(ro.class_index) + " in the header's " + std::to_string(rec.classes.size()));
        double v[7];
        for (int i = 0; i < 7; ++i) v[i] = r.number(o[std::size_t(2 + i)], name + "[" + std::to_string(2 + i) + "]");
        Eigen::Quaterniond qr(v[6], v[3], v[4], v[5]);
        if (std::abs(qr.norm() - 1.0) > 1e-3) r.fail(name, "orientation is not a unit quaternion (norm " + std::to_string(qr.norm()) + ")");
        ro.X_world_object = Eigen::Translation3d(v[0], v[1], v[2]) * qr.normalized();
        f.objects.push_back(ro);
      }
      rec.frames.push_back(std::move(f));
    }
  } catch (const std::runtime_error& e) {
    return Error{e.what()};
  }
  if (line == 0) return Error{source + ": empty (no header)"};
  if (rec.frames.empty()) return Error{source + ": no frames after the header"};
  return rec;
}

Expected<MotionRecording> read_motion_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return Error{"cannot open " + path + ": " + std::strerror(errno)};
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_motion(ss.str(), path);
}

}  // namespace ersa::cell
