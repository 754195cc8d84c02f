// The lab session without a socket: the protocol's phases driven by the participant's and the
// researcher's messages, the keys, hint requests answered from the console and counted, every
// answer written as it is given, a session started again continuing where it was; and the
// protocol file's errors naming file, line and field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ersa_source_dir.hpp"
#include "lab/lab_session.hpp"
#include "train/train_session.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::lab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kData = std::string(ERSA_SOURCE_DIR) + "/tests/lab/data";

LabProtocol protocol() {
  auto p = load_protocol_file(kData + "/protocol_small.yaml");
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

struct Fixture {
  task::Scenario scenario;
  std::string dir;
  std::unique_ptr<LabSession> lab;
  std::vector<std::string> made;  // training sessions' out dirs
  std::map<int, std::vector<json>> got;
  explicit Fixture(const std::string& name, bool fresh = true) {
    auto s = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
    if (!s) throw std::runtime_error(s.error().message);
    scenario = *s;
    dir = std::string(ERSA_TEST_OUTPUT_DIR) + "/" + name;
    if (fresh) fs::remove_all(dir);
    start();
  }
  void start() {
    LabConfig c;
    c.participant = 7;
    c.dir = dir;
    c.participant_key = "participant-key";
    c.researcher_key = "researcher-key";
    c.dt = scenario.physics.dt;
    lab = std::make_unique<LabSession>(protocol(), c, [this](const std::string& out, bool) {
      made.push_back(out);
      train::TrainConfig tc;
      tc.out_dir = out;
      tc.render_wrist = false;
      tc.diagram_svg = false;
      return std::make_unique<train::TrainSession>(scenario, tc);
    });
  }
  void collect() {
    for (auto& o : lab->take_outbox()) {
      if (o.binary) continue;
      got[o.client].push_back(json::parse(o.data));
    }
  }
  // The last message of this type to this client (or to everyone).
  json last(int client, const std::string& type) {
    collect();
    for (auto* list : {&got[client], &got[-1]})
      for (auto it = list->rbegin(); it != list->rend(); ++it)
        if ((*it)["type"] == type) return *it;
    return nullptr;
  }
  void send(int client, json m) {
    static std::int64_t seq = 0;
    m["seq"] = ++seq;
    lab->receive(client, m.dump());
  }
  std::string phase(int client) { return last(client, "lab")["phase"]["id"]; }
};

json read(const std::string& path) {
  std::ifstream f(path);
  return json::parse(f);
}

TEST(LabSession, KeysDecideTheRoleAndNothingElseConnects) {
  Fixture f("keys");
  EXPECT_LT(f.lab->connect_as("/ws"), 0);
  EXPECT_LT(f.lab->connect_as("/ws?key=guess"), 0);
  EXPECT_LT(f.lab->connect(), 0);
  EXPECT_EQ(f.lab->role_of("/ws?key=participant-key"), LabSession::Role::Participant);
  EXPECT_EQ(f.lab->role_of("/ws?x=1&key=researcher-key"), LabSession::Role::Researcher);
  const int r = f.lab->connect_as("/ws?key=researcher-key");
  ASSERT_GE(r, 0);
  EXPECT_EQ(f.last(r, "lab")["role"], "researcher");
  // The console cannot move the participant through the protocol; the participant cannot use the console.
  f.send(r, {{"type", "lab"}, {"action", "consent"}, {"agree", true}});
  EXPECT_NE(f.last(r, "dropped")["reason"].get<std::string>().find("only the participant"), std::string::npos);
  const int p = f.lab->connect_as("/ws?key=participant-key");
  f.send(p, {{"type", "console"}, {"action", "end"}});
  EXPECT_NE(f.last(p, "dropped")["reason"].get<std::string>().find("only the researcher"), std::string::npos);
  EXPECT_EQ(f.phase(p), "consent");
}

TEST(LabSession, AWholeProtocolWithAHintFromTheConsoleAndAnswersWrittenAsGiven) {
  Fixture f("whole");
  const int p = f.lab->connect_as("/ws?key=participant-key");
  const int r = f.lab->connect_as("/ws?key=researcher-key");
  f.send(p, {{"type", "lab"}, {"action", "next"}});  // consent needs an answer
  EXPECT_EQ(f.phase(p), "consent");
  f.send(p, {{"type", "lab"}, {"action", "consent"}, {"agree", true}});
  EXPECT_EQ(f.phase(p), "introduction");
  EXPECT_EQ(read(f.dir + "/lab.json")["consent"], true);
  f.send(p, {{"type", "lab"}, {"action", "next"}});
  EXPECT_EQ(f.phase(p), "tutorial");
  ASSERT_EQ(f.made.size(), 1u);
  EXPECT_EQ(f.made[0], f.dir + "/practice");
  EXPECT_FALSE(f.last(p, "hello").is_null());  // the training page's session, to both pages
  EXPECT_EQ(f.last(r, "hello")["role"], "viewer");
  EXPECT_TRUE(f.lab->is_hand(p));
  EXPECT_FALSE(f.lab->is_hand(r));
  f.send(p, {{"type", "lab"}, {"action", "next"}});
  EXPECT_EQ(f.phase(p), "practice");
  EXPECT_EQ(f.made.size(), 1u);  // the tutorial's cell goes on into the practice
  // The practice's time limit (0.5 s) ends it: the task begins in a new cell.
  for (int k = 0; k < 2000 && f.lab->phase().id == "practice"; ++k) f.lab->step();
  EXPECT_EQ(f.phase(p), "task");
  ASSERT_EQ(f.made.size(), 2u);
  EXPECT_EQ(f.made[1], f.dir + "/teach");
  for (int k = 0; k < 100; ++k) f.lab->step();
  // A hint request goes to the console, which answers with the diagnosis; then one in its own words.
  f.send(p, {{"type", "hint"}});
  const json req = f.last(r, "hint_request");
  ASSERT_FALSE(req.is_null());
  EXPECT_EQ(req["request"], 1);
  EXPECT_FALSE(req["suggestion"].get<std::string>().empty());
  EXPECT_TRUE(f.last(p, "hint").is_null());  // not answered yet
  f.send(r, {{"type", "console"}, {"action", "hint"}, {"suggested", true}});
  EXPECT_EQ(f.last(p, "hint")["hints"], 1);
  EXPECT_EQ(f.last(p, "hint")["answer"], req["suggestion"]);
  f.send(r, {{"type", "console"}, {"action", "hint"}, {"text", "Try BRANCH over the object."}});
  EXPECT_EQ(f.last(p, "hint")["answer"], "Try BRANCH over the object.");
  const json console = f.last(r, "console");
  EXPECT_EQ(console["hints"], 2);
  EXPECT_EQ(console["hints_by_kind"]["researcher"], 1);
  EXPECT_EQ(console["hints_by_kind"][req["suggestion_kind"].get<std::string>()], 1);
  const json teach = read(f.dir + "/teach/teach.json");
  EXPECT_EQ(teach["hints"], 2);  // what the level counts
  EXPECT_EQ(teach["hints_by_kind"]["researcher"], 1);
  f.send(r, {{"type", "console"}, {"action", "note"}, {"text", "hesitates at the container"}});
  EXPECT_EQ(f.last(r, "console")["notes"].size(), 1u);
  EXPECT_EQ(read(f.dir + "/lab.json")["notes"][0]["text"], "hesitates at the container");
  f.send(p, {{"type", "score"}});  // in a study the task is scored at its end
  EXPECT_NE(f.last(p, "dropped")["reason"].get<std::string>().find("scored when it ends"), std::string::npos);
  f.send(p, {{"type", "lab"}, {"action", "next"}});
  EXPECT_EQ(f.phase(p), "questionnaire:sus");
  EXPECT_EQ(read(f.dir + "/lab.json")["outcome"], "completed");
  EXPECT_TRUE(fs::exists(f.dir + "/teach/session.jsonl"));
  EXPECT_EQ(f.last(p, "lab")["questionnaire"]["items"].size(), 10u);
  // Answers: outside the scale dropped; each valid one written at once.
  f.send(p, {{"type", "lab"}, {"action", "answer"}, {"questionnaire", "sus"}, {"item", "sus01"}, {"value", 6}});
  EXPECT_NE(f.last(p, "dropped")["reason"].get<std::string>().find("outside the scale"), std::string::npos);
  const int answers[10] = {4, 2, 4, 2, 4, 2, 4, 2, 4, 2};  // 75 (SUS by hand: 30 * 2.5)
  for (int i = 0; i < 10; ++i) {
    char id[8];
    std::snprintf(id, sizeof id, "sus%02d", i + 1);
    f.send(p, {{"type", "lab"}, {"action", "answer"}, {"questionnaire", "sus"}, {"item", id}, {"value", answers[i]}});
    EXPECT_EQ(f.last(p, "saved")["item"], id);
    EXPECT_EQ(read(f.dir + "/questionnaires.json")["sus"]["answers"][id], answers[i]);
  }
  EXPECT_EQ(read(f.dir + "/questionnaires.json")["sus"]["scores"]["sus"], 75.0);
  f.send(p, {{"type", "lab"}, {"action", "next"}});
  EXPECT_EQ(f.phase(p), "questionnaire:nasa_tlx");
  f.send(p, {{"type", "lab"}, {"action", "answer"}, {"questionnaire", "nasa_tlx"}, {"item", "mental"}, {"value", 55}});
  EXPECT_EQ(f.lab->scores().at("nasa_tlx_mental"), 55.0);
  EXPECT_FALSE(f.lab->scores().at("nasa_tlx").has_value());  // five scales not rated
  f.send(p, {{"type", "lab"}, {"action", "next"}});
  EXPECT_EQ(f.phase(p), "thanks");
  EXPECT_TRUE(f.lab->finished());
  EXPECT_TRUE(f.last(p, "lab")["finished"]);
  // Every phase was logged with its times.
  const json rec = read(f.dir + "/lab.json");
  std::vector<std::string> ids;
  for (const auto& ph : rec["phases"]) ids.push_back(ph["id"]);
  EXPECT_EQ(ids, (std::vector<std::string>{"consent", "introduction", "tutorial", "practice", "task", "questionnaire:sus",
                                           "questionnaire:nasa_tlx", "thanks"}));
  EXPECT_FALSE(rec["phases"][4]["left_utc"].get<std::string>().empty());
  std::ifstream ev(f.dir + "/lab_events.jsonl");
  int lines = 0;
  for (std::string l; std::getline(ev, l);) {
    ++lines;
    EXPECT_FALSE(json::parse(l)["event"].is_null());
  }
  EXPECT_GT(lines, 20);
}

TEST(LabSession, StartedAgainItContinuesWhereTheParticipantWas) {
  {
    Fixture f("resume");
    const int p = f.lab->connect_as("/ws?key=participant-key");
    f.send(p, {{"type", "lab"}, {"action", "consent"}, {"agree", true}});
    f.send(p, {{"type", "lab"}, {"action", "next"}});
    f.send(p, {{"type", "lab"}, {"action", "next"}});
    f.send(p, {{"type", "lab"}, {"action", "next"}});
    EXPECT_EQ(f.phase(p), "task");
    for (int k = 0; k < 50; ++k) f.lab->step();
    // The server is killed here: nothing is finished, the object simply goes.
  }
  Fixture g("resume", /*fresh=*/false);
  const int p = g.lab->connect_as("/ws?key=participant-key");
  EXPECT_EQ(g.phase(p), "task");  // the task starts again; what the cut-off one wrote is kept
  EXPECT_TRUE(fs::exists(g.dir + "/interrupted-1/teach/session.jsonl"));
  EXPECT_TRUE(fs::exists(g.dir + "/teach/session.jsonl"));
  g.send(p, {{"type", "lab"}, {"action", "next"}});
  g.send(p, {{"type", "lab"}, {"action", "answer"}, {"questionnaire", "sus"}, {"item", "sus03"}, {"value", 5}});
  g.lab.reset();
  g.start();  // again, in the questionnaire: the answer is there
  const int q = g.lab->connect_as("/ws?key=participant-key");
  EXPECT_EQ(g.phase(q), "questionnaire:sus");
  EXPECT_EQ(g.last(q, "lab")["answers"]["sus03"], 5);
}

TEST(LabSession, ADeclinedConsentEndsTheSession) {
  Fixture f("declined");
  const int p = f.lab->connect_as("/ws?key=participant-key");
  f.send(p, {{"type", "lab"}, {"action", "consent"}, {"agree", false}});
  EXPECT_EQ(f.phase(p), "thanks");
  EXPECT_EQ(read(f.dir + "/lab.json")["outcome"], "declined");
  EXPECT_TRUE(f.made.empty());
}

std::string protocol_error(const std::string& yaml) {
  const std::string path = std::string(ERSA_TEST_OUTPUT_DIR) + "/bad_protocol.yaml";
  fs::create_directories(ERSA_TEST_OUTPUT_DIR);
  std::ofstream(path) << yaml;
  auto p = load_protocol_file(path);
  return p ? "" : p.error().message;
}

TEST(LabProtocol, ErrorsNameFileLineAndField) {
  std::ifstream in(kData + "/protocol_small.yaml");
  std::string good((std::istreambuf_iterator<char>(in)), {});
  const std::string rel = "../../../";  // the test output dir is not the data dir: absolute paths
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    for (std::size_t k; (k = s.find(rel)) != std::string::npos;) s.replace(k, rel.size(), std::string(ERSA_SOURCE_DIR) + "/");
    return s;
  };
  EXPECT_EQ(protocol_error(with("x", "x")), "");
  EXPECT_NE(protocol_error(with("time_limit_s: 600", "time_limit_s: 0")).find("bad_protocol.yaml:10:"), std::string::npos);
  EXPECT_NE(protocol_error(with("time_limit_s: 600", "time_limit_s: 0")).find("task.time_limit_s"), std::string::npos);
  EXPECT_NE(protocol_error(with("questionnaires/sus.yaml", "questionnaires/none.yaml")).find("questionnaires[0]: no file"), std::string::npos);
  EXPECT_NE(protocol_error(with("introduction:", "intro:")).find("bad_protocol.yaml:"), std::string::npos);
  EXPECT_NE(protocol_error(with("introduction:", "intro:")).find("intro"), std::string::npos);
  // A questionnaire with an error: the questionnaire's own file and line, inside the protocol's field.
  const std::string bad_q = std::string(ERSA_TEST_OUTPUT_DIR) + "/bad_q.yaml";
  std::ofstream(bad_q) << "version: 1\nid: q\ntitle: Q\nscale: {min: 1, max: 5}\nitems:\n  - {id: a}\nscore: {source: lab}\nmissing: {rule: none, source: lab}\n";
  const std::string e = protocol_error(with("../../../scenarios/questionnaires/nasa_tlx.yaml", bad_q));
  EXPECT_NE(e.find("questionnaires[1]: " + bad_q + ":6:"), std::string::npos) << e;
}

}  // namespace
}  // namespace ersa::lab
