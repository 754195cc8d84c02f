#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include "ersa/session_log.hpp"

namespace ersa::session {
namespace {

Header test_header() {
  Header h;
  h.rate_hz = 500;
  h.scenario = "scenarios/study.yaml";
  h.seed = 18446744073709551557ull;  // needs all 64 bits
  h.source = "simulated";
  h.extra = {{"operator_profile", "careful"}};
  return h;
}

const char* kHeaderLine =
    R"({"type":"header","format":"ersa-session","version":1,"robot":"kuka_lwr4_2f85","rate_hz":100,"scenario":"s.yaml","seed":3,"source":"recorded"})";

std::string sample_line(double t, int n_q = 7) {
  std::string s = R"({"type":"sample","t":)" + std::to_string(t) + R"(,"q":[)";
  for (int i = 0; i < n_q; ++i) s += (i ? ",0.1" : "0.1");
  return s + R"(],"gripper":0.085})";
}

TEST(SessionLog, RoundTripIsExact) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-2.9, 2.9);
  std::ostringstream out;
  std::vector<Sample> samples;
  {
    SessionWriter w(out, test_header());
    for (int i = 0; i < 200; ++i) {
      Sample s;
      s.t = 0.002 * i + 1e-13 * i;  // awkward doubles
      for (double& q : s.q) q = u(rng);
      if (i % 3 == 0) s.gripper = i % 2 ? ToolState::Closed : ToolState::Open;
      else s.gripper = 0.085 * std::abs(std::sin(i));
      samples.push_back(s);
      w.write(s);
      if (i == 50) w.write(ButtonPress{s.t, "BRANCH"});
      if (i == 60) w.write(Event{s.t, "gesture", {{"gesture", "pin_down"}, {"confidence", 0.9}}});
    }
    w.write(Annotation{0.1, 0.3, "pin_down", {{"command", "absolute"}}});
    EXPECT_EQ(w.lines_written(), 1 + 200 + 3);
  }
  std::istringstream in(out.str());
  auto log = read_session(in, "mem");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->header.rate_hz, 500);
  EXPECT_EQ(log->header.seed, 18446744073709551557ull);
  EXPECT_EQ(log->header.scenario, "scenarios/study.yaml");
  EXPECT_EQ(log->header.extra.at("operator_profile"), "careful");
  ASSERT_EQ(log->samples.size(), samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(log->samples[i].t, samples[i].t);
    EXPECT_EQ(log->samples[i].q, samples[i].q);  // bit-exact
    EXPECT_EQ(log->samples[i].gripper, samples[i].gripper);
  }
  ASSERT_EQ(log->buttons.size(), 1u);
  EXPECT_EQ(log->buttons[0].button, "BRANCH");
  ASSERT_EQ(log->events.size(), 1u);
  EXPECT_EQ(log->events[0].kind, "gesture");
  EXPECT_EQ(log->events[0].data.at("gesture"), "pin_down");
  ASSERT_EQ(log->annotations.size(), 1u);
  EXPECT_EQ(log->annotations[0].intent, "pin_down");
  EXPECT_EQ(log->annotations[0].data.at("command"), "absolute");
  EXPECT_TRUE(log->warnings.empty());
}

TEST(SessionLog, WriterLosesNothingWhenTheProcessDies) {
  const std::string path = ::testing::TempDir() + "ersa_session_crash.jsonl";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    auto w = SessionWriter::open(path, test_header());
    if (!w) _exit(3);
    for (int i = 0; i < 100; ++i) {
      Sample s;
      s.t = 0.01 * i;
      w->write(s);
    }
    w->write(ButtonPress{1.0, "RUN"});
    _exit(0);  // no destructors, no stdio flush: only what write() flushed survives
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  auto log = read_session_file(path);
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->samples.size(), 100u);
  ASSERT_EQ(log->buttons.size(), 1u);
  EXPECT_EQ(log->buttons[0].button, "RUN");
  std::remove(path.c_str());
}

TEST(SessionLog, WriterRefusesRecordsThatWouldBreakTheLog) {
  std::ostringstream out;
  SessionWriter w(out, test_header());
  Sample s;
  s.t = 1.0;
  w.write(s);
  Sample back = s;
  back.t = 0.5;
  EXPECT_THROW(w.write(back), std::invalid_argument);
  EXPECT_THROW(w.write(s), std::invalid_argument);  // same time twice
  Sample nan = s;
  nan.t = 2.0;
  nan.q[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.write(nan), std::invalid_argument);
  EXPECT_THROW(w.write(ButtonPress{3.0, "lower"}), std::invalid_argument);
  EXPECT_THROW(w.write(Annotation{2.0, 1.0, "pin_down", {}}), std::invalid_argument);
  EXPECT_THROW(w.write(Event{3.0, "gesture", {{"kind", "pin_down"}}}), std::invalid_argument);  // reserved key
  // Nothing refused reached the output.
  std::istringstream in(out.str());
  auto log = read_session(in, "mem");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->samples.size(), 1u);
}

struct BrokenCase {
  const char* name;
  std::string text;
  int line;
  const char* message;  // substring of the error
};

std::string lines(std::initializer_list<std::string> ls, bool final_newline = true) {
  std::string s;
  for (const auto& l : ls) s += l + "\n";
  if (!final_newline && !s.empty()) s.pop_back();
  return s;
}

TEST(SessionLog, BrokenLogsNameTheLine) {
  const std::string h = kHeaderLine;
  const std::string s1 = sample_line(0.01), s2 = sample_line(0.02), s3 = sample_line(0.03);
  std::string truncated = lines({h, s1, s2}) + s3.substr(0, s3.size() / 2);
  std::string q_null = s2;
  q_null.replace(q_null.find("[0.1"), 4, "[null");
  std::string t_string = s2;
  t_string.replace(t_string.find("0.020000"), 8, "\"0.02\"");
  const std::vector<BrokenCase> cases = {
      {"empty file", "", 1, "empty file"},
      {"no header", lines({s1}), 1, "first line must be the header"},
      {"wrong format", lines({R"({"type":"header","format":"other","version":1})"}), 1, "format is \"other\""},
      {"future version",
       lines({R"({"type":"header","format":"ersa-session","version":2,"robot":"r","rate_hz":1,"scenario":"","seed":0,"source":"x"})"}),
       1, "unsupported version 2"},
      {"header missing rate", lines({R"({"type":"header","format":"ersa-session","version":1,"robot":"r"})"}), 1,
       "missing field \"rate_hz\""},
      {"truncated last line", truncated, 4, "truncated line"},
      {"unordered times", lines({h, s1, s3, s2}), 4, "before the previous line"},
      {"repeated sample time", lines({h, s1, s2, s2}), 4, "repeats"},
      {"button before sample time", lines({h, s1, s3, R"({"type":"button","t":0.02,"button":"RUN"})"}), 4, "before the previous"},
      {"missing q", lines({h, s1, R"({"type":"sample","t":0.5,"gripper":0.0})"}), 3, "missing field \"q\""},
      {"missing t", lines({h, R"({"type":"sample","q":[0,0,0,0,0,0,0],"gripper":0.0})"}), 2, "missing field \"t\""},
      {"missing gripper", lines({h, R"({"type":"sample","t":0.1,"q":[0,0,0,0,0,0,0]})"}), 2, "missing field \"gripper\""},
      {"six joints", lines({h, s1, sample_line(0.02, 6)}), 3, "has 6 values, expected 7"},
      {"eight joints", lines({h, sample_line(0.01, 8)}), 2, "has 8 values"},
      {"NaN as null", lines({h, s1, q_null}), 3, "q[0] is null"},
      {"NaN literal", lines({h, s1, R"({"type":"sample","t":0.5,"q":[NaN,0,0,0,0,0,0],"gripper":0})"}), 3, "not valid JSON"},
      {"t is a string", lines({h, s1, t_string}), 3, "field \"t\" must be a number"},
      {"q is not an array", lines({h, R"({"type":"sample","t":0.5,"q":3,"gripper":0})"}), 2, "must be an array"},
      {"bad gripper", lines({h, R"({"type":"sample","t":0.5,"q":[0,0,0,0,0,0,0],"gripper":"ajar"})"}), 2, "\"ajar\""},
      {"negative gripper", lines({h, R"({"type":"sample","t":0.5,"q":[0,0,0,0,0,0,0],"gripper":-0.01})"}), 2, "negative"},
      {"unknown type", lines({h, s1, R"({"type":"teleport","t":1})"}), 3, "unknown line type \"teleport\""},
      {"no type", lines({h, s1, R"({"t":1})"}), 3, "missing field \"type\""},
      {"second header", lines({h, s1, h}), 3, "a second header"},
      {"broken JSON mid-file", lines({h, s1, "{\"type\":\"sample\",,}", s3}), 3, "not valid JSON"},
      {"empty line", lines({h, s1, "", s2}), 3, "empty line"},
      {"not an object", lines({h, "[1,2]"}), 2, "expected a JSON object"},
      {"lower-case button", lines({h, R"({"type":"button","t":1,"button":"run"})"}), 2, "upper-case"},
      {"button without name", lines({h, R"({"type":"button","t":1})"}), 2, "missing field \"button\""},
      {"event without kind", lines({h, R"({"type":"event","t":1})"}), 2, "missing field \"kind\""},
      {"annotation backwards", lines({h, R"({"type":"annotation","t_start":2,"t_end":1,"intent":"pin_up"})"}), 2, "t_end is before"},
      {"annotation missing intent", lines({h, R"({"type":"annotation","t_start":1,"t_end":2})"}), 2, "missing field \"intent\""},
  };
  for (const BrokenCase& c : cases) {
    std::istringstream in(c.text);
    auto log = read_session(in, "broken.jsonl");
    ASSERT_FALSE(log) << c.name;
    const std::string expected_prefix = "broken.jsonl:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(log.error().message.rfind(expected_prefix, 0), 0u) << c.name << ": " << log.error().message;
    EXPECT_NE(log.error().message.find(c.message), std::string::npos) << c.name << ": " << log.error().message;
  }
}

TEST(SessionLog, AnnotationsMayComeAfterTheFactAndUnknownFieldsSurvive) {
  const std::string text = lines({kHeaderLine, sample_line(0.01), sample_line(0.02),
                                  R"({"type":"annotation","t_start":0.0,"t_end":0.015,"intent":"pin_down","place":"p1"})",
                                  R"({"type":"event","t":0.02,"kind":"object_arrived","class":"cube"})"});
  std::istringstream in(text);
  auto log = read_session(in, "ok.jsonl");
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->annotations.at(0).data.at("place"), "p1");
  EXPECT_EQ(log->events.at(0).data.at("class"), "cube");
  EXPECT_EQ(log->header.source, "recorded");
}

TEST(SessionLog, TruncatedLastLineCanBeRecovered) {
  const std::string s3 = sample_line(0.03);
  const std::string text = lines({kHeaderLine, sample_line(0.01), sample_line(0.02)}) + s3.substr(0, 20);
  std::istringstream in(text);
  auto log = read_session(in, "crash.jsonl", ReadOptions{.tolerate_truncated_last_line = true});
  ASSERT_TRUE(log) << log.error().message;
  EXPECT_EQ(log->samples.size(), 2u);
  ASSERT_EQ(log->warnings.size(), 1u);
  EXPECT_NE(log->warnings[0].find("crash.jsonl:4"), std::string::npos);
  // A complete last line without a final newline is fine either way.
  std::istringstream in2(lines({kHeaderLine, sample_line(0.01)}, /*final_newline=*/false));
  auto log2 = read_session(in2, "nofinal.jsonl");
  ASSERT_TRUE(log2) << log2.error().message;
  EXPECT_EQ(log2->samples.size(), 1u);
}

TEST(SessionLog, StreamingReaderGivesRecordsInFileOrder) {
  const std::string text = lines({kHeaderLine, sample_line(0.01), R"({"type":"button","t":0.01,"button":"GRIPPER"})",
                                  sample_line(0.02)});
  std::istringstream in(text);
  SessionReader r(in, "s");
  ASSERT_TRUE(r.read_header());
  std::vector<size_t> kinds;
  for (;;) {
    auto rec = r.next();
    ASSERT_TRUE(rec) << rec.error().message;
    if (!rec->has_value()) break;
    kinds.push_back((*rec)->index());
  }
  EXPECT_EQ(kinds, (std::vector<size_t>{0, 1, 0}));
  EXPECT_EQ(r.line_number(), 4);
}

TEST(SessionLog, OpenFailsWithThePath) {
  auto w = SessionWriter::open("/nonexistent-dir/x.jsonl", Header{});
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("/nonexistent-dir/x.jsonl"), std::string::npos);
  auto r = read_session_file("/nonexistent-dir/x.jsonl");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace ersa::session
