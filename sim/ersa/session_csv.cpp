#include "ersa/session_csv.hpp"

#include "ersa/csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

namespace ersa::session {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxRows = 50'000'000;      // ~70 h at 200 Hz: more is not a session
constexpr std::size_t kMaxOutputSamples = 100'000'000;

using csv::Cell;
using csv::Row;
using csv::parse_number;

Expected<std::vector<Row>> split_csv(const std::string& text, const std::string& name) {
  return csv::split(text, name, kMaxRows);
}

std::string where(const std::string& name, const Row& r, const Cell& c) {
  return name + ":" + std::to_string(r.line) + ":" + std::to_string(c.col);
}

double seconds_per(TimeUnit u) {
  switch (u) {
    case TimeUnit::Second: return 1.0;
    case TimeUnit::Millisecond: return 1e-3;
    case TimeUnit::Microsecond: return 1e-6;
    case TimeUnit::Nanosecond: return 1e-9;
  }
  return 1.0;
}

// Index of the column named `want` in the header row, or -1.
int column(const Row& header, const std::string& want) {
  for (std::size_t i = 0; i < header.cells.size(); ++i)
    if (header.cells[i].text == want) return static_cast<int>(i);
  return -1;
}

Expected<int> time_column(const Row& header, const std::string& given, const std::string& name) {
  if (!given.empty()) {
    const int c = column(header, given);
    if (c < 0) return make_error(name + ":" + std::to_string(header.line) + ": no time column \"" + given + "\"");
    return c;
  }
  for (const char* n : {"t", "time"})
    if (const int c = column(header, n); c >= 0) return c;
  return make_error(name + ":" + std::to_string(header.line) + ": no time column (named \"t\" or \"time\"; --time-column names another)");
}

}  // namespace

Expected<SessionLog> session_from_csv(const std::string& joints_csv, const std::string& joints_name,
                                      const std::string& buttons_csv, const std::string& buttons_name,
                                      const CsvImportOptions& o) {
  if (o.joints.size() != static_cast<std::size_t>(kJointCount))
    return make_error("convert: " + std::to_string(o.joints.size()) + " joint names given, the session format has " +
                      std::to_string(kJointCount));
  if (!(o.rate_hz >= 1.0 && o.rate_hz <= 10000.0)) return make_error("convert: rate_hz must be in [1, 10000]");
  if (!(o.max_gap_s > 0.0)) return make_error("convert: max_gap_s must be positive");
  for (const auto& [joint, col] : o.column_of)
    if (std::find(o.joints.begin(), o.joints.end(), joint) == o.joints.end())
      return make_error("convert: --map names \"" + joint + "\", which is not a joint of the robot model");

  auto rows = split_csv(joints_csv, joints_name);
  if (!rows) return rows.error();
  if (rows->empty()) return make_error(joints_name + ": empty (a header row of column names is needed)");
  const Row& header = rows->front();
  auto tc = time_column(header, o.time_column, joints_name);
  if (!tc) return tc.error();
  std::vector<int> joint_col;
  for (const auto& j : o.joints) {
    const auto it = o.column_of.find(j);
    const std::string want = it != o.column_of.end() ? it->second : j;
    int c = column(header, want);
    // The joint's own name wins over its alias; a --map never falls back.
    const auto alias = o.alias_of.find(j);
    const bool try_alias = it == o.column_of.end() && alias != o.alias_of.end() && !alias->second.empty();
    if (c < 0 && try_alias) c = column(header, alias->second);
    if (c < 0) {
      std::string have;
      for (const auto& cell : header.cells) have += (have.empty() ? "" : ", ") + cell.text;
      const std::string also = try_alias ? " or \"" + alias->second + "\"" : "";
      return make_error(joints_name + ":" + std::to_string(header.line) + ": no column \"" + want + "\"" + also + " for joint " + j +
                        " (columns: " + have + "; --map JOINT=COLUMN maps names)");
    }
    joint_col.push_back(c);
  }
  int gripper_col = -1;
  if (!o.gripper_column.empty()) {
    gripper_col = column(header, o.gripper_column);
    if (gripper_col < 0) return make_error(joints_name + ":" + std::to_string(header.line) + ": no gripper column \"" + o.gripper_column + "\"");
  }

  const double t_scale = seconds_per(o.time_unit);
  const double q_scale = o.angle_unit == AngleUnit::Degree ? kPi / 180.0 : 1.0;
  struct Raw {
    double t;
    std::array<double, kJointCount> q;
    GripperReading gripper;
  };
  std::vector<Raw> raw;
  raw.reserve(rows->size() - 1);
  std::optional<double> t_first;
  for (std::size_t k = 1; k < rows->size(); ++k) {
    const Row& r = (*rows)[k];
    if (r.cells.size() != header.cells.size())
      return make_error(joints_name + ":" + std::to_string(r.line) + ": " + std::to_string(r.cells.size()) + " cells, the header has " +
                        std::to_string(header.cells.size()));
    Raw s{};
    const Cell& tcell = r.cells[static_cast<std::size_t>(*tc)];
    const auto t = parse_number(tcell.text);
    if (!t) return make_error(where(joints_name, r, tcell) + ": time \"" + tcell.text + "\" is not a number");
    if (!t_first) t_first = *t;
    s.t = (*t - *t_first) * t_scale;
    if (!raw.empty()) {
      const double dt = s.t - raw.back().t;
      if (!(dt > 0)) return make_error(where(joints_name, r, tcell) + ": time " + tcell.text + " does not increase (rows must be in time order)");
      if (dt > o.max_gap_s)
        return make_error(where(joints_name, r, tcell) + ": gap of " + std::to_string(dt) + " s before this row (more than max gap " +
                          std::to_string(o.max_gap_s) + " s: the recording is broken there)");
    }
    for (int j = 0; j < kJointCount; ++j) {
      const Cell& c = r.cells[static_cast<std::size_t>(joint_col[static_cast<std::size_t>(j)])];
      const auto v = parse_number(c.text);
      if (!v) return make_error(where(joints_name, r, c) + ": joint " + o.joints[static_cast<std::size_t>(j)] + ": \"" + c.text + "\" is not a number");
      s.q[static_cast<std::size_t>(j)] = *v * q_scale;
      if (std::abs(s.q[static_cast<std::size_t>(j)]) > 4 * kPi)
        return make_error(where(joints_name, r, c) + ": joint " + o.joints[static_cast<std::size_t>(j)] + " = " + c.text +
                          (o.angle_unit == AngleUnit::Radian ? " rad: beyond 4 pi (degrees? use --units deg)" : " deg: beyond 720 degrees"));
    }
    if (gripper_col >= 0) {
      const Cell& c = r.cells[static_cast<std::size_t>(gripper_col)];
      if (c.text == "open") s.gripper = ToolState::Open;
      else if (c.text == "closed") s.gripper = ToolState::Closed;
      else if (const auto v = parse_number(c.text); v && *v >= 0 && *v <= 1) s.gripper = *v;
      else return make_error(where(joints_name, r, c) + ": gripper \"" + c.text + "\": an opening in m (0..1) or open/closed");
    }
    raw.push_back(s);
  }
  if (raw.size() < 2) return make_error(joints_name + ": fewer than two rows of joint states");

  SessionLog log;
  log.header = o.header;
  log.header.source = "converted";
  log.header.rate_hz = o.rate_hz;
  const double period = 1.0 / o.rate_hz;
  const double duration = raw.back().t;
  const double n_out = std::floor(duration / period + 1e-9) + 1;
  if (n_out > static_cast<double>(kMaxOutputSamples))
    return make_error(joints_name + ": " + std::to_string(duration) + " s at " + std::to_string(o.rate_hz) + " Hz is more than " +
                      std::to_string(kMaxOutputSamples) + " samples");
  log.samples.reserve(static_cast<std::size_t>(n_out));
  std::size_t k = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n_out); ++i) {
    const double t = static_cast<double>(i) * period;
    while (k + 2 < raw.size() && raw[k + 1].t <= t) ++k;
    const Raw& a = raw[k];
    const Raw& b = raw[k + 1];
    const double w = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
    Sample s;
    s.t = t;
    for (std::size_t j = 0; j < static_cast<std::size_t>(kJointCount); ++j) s.q[j] = a.q[j] + w * (b.q[j] - a.q[j]);
    // An opening is interpolated; a discrete state holds until the next row.
    if (std::holds_alternative<double>(a.gripper) && std::holds_alternative<double>(b.gripper))
      s.gripper = std::get<double>(a.gripper) + w * (std::get<double>(b.gripper) - std::get<double>(a.gripper));
    else
      s.gripper = w < 1.0 ? a.gripper : b.gripper;
    log.samples.push_back(s);
  }

  if (!buttons_csv.empty()) {
    auto brows = split_csv(buttons_csv, buttons_name);
    if (!brows) return brows.error();
    if (brows->empty()) return make_error(buttons_name + ": empty (a header row t,button is needed)");
    const Row& bh = brows->front();
    auto btc = time_column(bh, "", buttons_name);
    if (!btc) return btc.error();
    const int bc = column(bh, "button");
    if (bc < 0) return make_error(buttons_name + ":" + std::to_string(bh.line) + ": no column \"button\"");
    for (std::size_t i = 1; i < brows->size(); ++i) {
      const Row& r = (*brows)[i];
      if (r.cells.size() != bh.cells.size())
        return make_error(buttons_name + ":" + std::to_string(r.line) + ": " + std::to_string(r.cells.size()) + " cells, the header has " +
                          std::to_string(bh.cells.size()));
      const Cell& tcell = r.cells[static_cast<std::size_t>(*btc)];
      const auto t = parse_number(tcell.text);
      if (!t) return make_error(where(buttons_name, r, tcell) + ": time \"" + tcell.text + "\" is not a number");
      ButtonPress b;
      b.t = (*t - *t_first) * t_scale;
      if (b.t < 0 || b.t > duration)
        return make_error(where(buttons_name, r, tcell) + ": button at " + tcell.text + " is outside the joint recording");
      if (!log.buttons.empty() && b.t < log.buttons.back().t)
        return make_error(where(buttons_name, r, tcell) + ": time goes backwards");
      const Cell& c = r.cells[static_cast<std::size_t>(bc)];
      for (char ch : c.text) b.button.push_back(static_cast<char>(ch >= 'a' && ch <= 'z' ? ch - 'a' + 'A' : ch));
      const auto& known = known_buttons();
      if (std::find(known.begin(), known.end(), b.button) == known.end()) {
        std::string list;
        for (const auto& k2 : known) list += (list.empty() ? "" : ", ") + k2;
        return make_error(where(buttons_name, r, c) + ": unknown button \"" + c.text + "\" (known: " + list + ")");
      }
      log.buttons.push_back(b);
    }
  }
  return log;
}

}  // namespace ersa::session
