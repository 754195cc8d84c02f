// The server -> page messages (train/page_messages.hpp): written from their declarations, the
// schema generated from the same, and "scoring" on its way to the page before Score runs.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "train/page_messages.hpp"
#include "train/train_session.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::train {
namespace {

using nlohmann::json;

TEST(PageMessages, AreWrittenTypeFirstFromTheirFields) {
  EXPECT_EQ(page::to_text(page::Scoring{}), R"({"type":"scoring"})");
  EXPECT_EQ(page::to_text(page::Dropped{"why"}), R"({"type":"dropped","reason":"why"})");
  EXPECT_EQ(page::to_text(page::Role{page::PageRole::Hand}), R"({"type":"role","role":"hand"})");
  // A drawable is the flat array the page reads, its mesh an integer; optional fields are absent.
  page::State s;
  s.d.push_back({3, {0.1, 0.2, 0.3}, {0, 0, 0, 1}, {1, 1, 1}, {0.5, 0.5, 0.5, 1}});
  const json j = json::parse(page::to_text(s));
  EXPECT_EQ(j["d"][0].dump(), "[3,0.1,0.2,0.3,0.0,0.0,0.0,1.0,1.0,1.0,1.0,0.5,0.5,0.5,1.0]");
  EXPECT_FALSE(j.contains("replay"));
  EXPECT_EQ(j["q"].size(), 7u);
  page::ProgramDiagram p;
  p.version = 2;
  EXPECT_EQ(json::parse(page::to_text(p))["version"], 2);
}

TEST(PageMessages, TheSchemaDeclaresEveryMessageStrictly) {
  const auto schema = page::page_messages_schema();
  const auto types = page::page_message_types();
  ASSERT_EQ(schema["oneOf"].size(), types.size());
  for (const auto& t : {"hello", "role", "released", "dropped", "tutorial", "hint", "scoring", "score", "pong", "feedback", "program",
                        "state", "scene"})
    EXPECT_NE(std::find(types.begin(), types.end(), t), types.end()) << t;
  for (const auto& t : types) {
    const auto& d = schema["$defs"][t];
    EXPECT_EQ(d["properties"]["type"]["const"], t);
    EXPECT_EQ(d["additionalProperties"], false) << t;
    EXPECT_EQ(d["required"][0], "type") << t;
  }
  // Required: every field but the optional ones.
  const auto& hello = schema["$defs"]["hello"];
  auto required = [&](const char* f) {
    for (const auto& r : hello["required"])
      if (r == f) return true;
    return false;
  };
  EXPECT_TRUE(required("client"));
  EXPECT_TRUE(required("buttons"));
  EXPECT_FALSE(required("tutorial"));
  EXPECT_FALSE(required("replay"));
  EXPECT_EQ(hello["properties"]["role"]["enum"], nlohmann::ordered_json::parse(R"(["hand","viewer"])"));
  EXPECT_EQ(hello["properties"]["replay"]["properties"]["steps"]["items"]["additionalProperties"], false);
  const auto& d = schema["$defs"]["state"]["properties"]["d"]["items"];
  EXPECT_EQ(d["prefixItems"][0]["type"], "integer");
  EXPECT_EQ(d["items"]["type"], "number");
  EXPECT_EQ(d["minItems"], 15);
  EXPECT_EQ(schema["$defs"]["state"]["properties"]["q"]["maxItems"], 7);
}

// Score blocks the session for the whole test schedule: "scoring" is handed to the server (the
// blocking hook sends the outbox) before the run starts, the score after it.
TEST(PageMessages, ScoringReachesThePageBeforeTheScoreRuns) {
  auto scenario = task::load_scenario_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/dip_or_place.yaml");
  ASSERT_TRUE(scenario) << scenario.error().message;
  TrainConfig c;
  c.render_wrist = false;
  c.diagram_svg = false;
  TrainSession s(*scenario, c);
  const int client = s.connect();
  std::vector<std::string> sent;  // types, in the order the server got them
  auto flush = [&] {
    for (auto& o : s.take_outbox())
      if (!o.binary) sent.push_back(json::parse(o.data)["type"]);
  };
  flush();
  s.set_blocking_hook(flush);
  std::vector<std::string> sent_when_run;
  s.set_score_fn([&](const ersa::Program&, int, int) {
    sent_when_run = sent;
    return json{{"objects_total", 0}};
  });
  s.receive(client, R"({"type":"score","seq":1})");
  flush();
  ASSERT_FALSE(sent_when_run.empty());
  EXPECT_EQ(sent_when_run.back(), "scoring");
  EXPECT_EQ(sent.back(), "score");
}

}  // namespace
}  // namespace ersa::train
