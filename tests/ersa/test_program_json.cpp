#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "ersa/program_json.hpp"
#include "ersa/validator.hpp"

using namespace ersa;

namespace {

const std::string kReference = std::string(ERSA_SOURCE_DIR) + "/scenarios/programs/dip_or_place.json";

std::string read(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string minimal(const std::string& update = R"({"kind": "save", "variable": 1})",
                    const std::string& extra_state_fields = "") {
  return R"({"format": "ersa-program", "version": 1, "name": "m", "variables": 1, "initial_state": "a",
    "states": [{"name": "a")" + extra_state_fields + R"(}, {"name": "b"}], "inputs": [],
    "transitions": [{"from": "a", "to": "b", "input": "epsilon", "update": )" + update + "}]}";
}

void expect_error(const std::string& text, const std::string& fragment) {
  auto p = parse_program_json(text, "test.json");
  ASSERT_FALSE(p) << "accepted: " << text;
  EXPECT_NE(p.error().message.find(fragment), std::string::npos) << p.error().message;
  EXPECT_NE(p.error().message.find("test.json"), std::string::npos) << p.error().message;
}

}  // namespace

TEST(ProgramJson, ReferenceRoundTripPreservesProgram) {
  auto a = load_program_file(kReference);
  ASSERT_TRUE(a) << a.error().message;
  const std::string once = program_to_json(*a);
  auto b = parse_program_json(once);
  ASSERT_TRUE(b) << b.error().message;
  ASSERT_EQ(a->transitions().size(), b->transitions().size());
  for (size_t i = 0; i < a->transitions().size(); ++i) {
    const auto& ta = a->transitions()[i];
    const auto& tb = b->transitions()[i];
    EXPECT_EQ(ta.from, tb.from);
    EXPECT_EQ(ta.to, tb.to);
    EXPECT_EQ(ta.input, tb.input);
    EXPECT_EQ(ta.update.kind, tb.update.kind);
    EXPECT_EQ(ta.update.variable, tb.update.variable);
    EXPECT_EQ(ta.update.p_bar.tool, tb.update.p_bar.tool);
    EXPECT_LT((ta.update.p_bar.X_world_tcp.matrix() - tb.update.p_bar.X_world_tcp.matrix()).norm(), 1e-14);
  }
  ASSERT_EQ(a->inputs().size(), b->inputs().size());
  for (size_t i = 0; i < a->inputs().size(); ++i) {
    const auto& ca = std::get<ConeRegion>(a->inputs()[i].conditions[0].region);
    const auto& cb = std::get<ConeRegion>(b->inputs()[i].conditions[0].region);
    EXPECT_EQ(ca.bearing_camera, cb.bearing_camera);
    EXPECT_EQ(ca.half_angle, cb.half_angle);
    EXPECT_EQ(ca.range_max, cb.range_max);
  }
}

TEST(ProgramJson, MinimalParses) {
  auto p = parse_program_json(minimal());
  ASSERT_TRUE(p) << p.error().message;
  EXPECT_EQ(p->states().size(), 2u);
  EXPECT_EQ(p->transitions()[0].update.kind, UpdateKind::Save);
}

TEST(ProgramJson, MalformedSyntaxNamesLine) {
  expect_error("{\n  \"format\": \"ersa-program\",\n  \"version\": 1,\n  oops\n}", "line 4");
}

TEST(ProgramJson, TruncatedInput) {
  const std::string full = read(kReference);
  for (size_t cut : {size_t(0), size_t(1), full.size() / 3, full.size() / 2, full.size() - 3}) {
    auto p = parse_program_json(full.substr(0, cut), "test.json");
    EXPECT_FALSE(p) << "cut at " << cut;
    if (!p) {
      EXPECT_NE(p.error().message.find("malformed JSON"), std::string::npos);
    }
  }
}

TEST(ProgramJson, MistypedFieldsNameTheirPath) {
  expect_error(minimal(R"({"kind": "save", "variable": "one"})"), "/transitions/0/update/variable");
  expect_error(minimal(R"({"kind": "teleport", "variable": 1})"), "unknown update kind");
  expect_error(minimal(R"({"kind": "absolute", "pose": {"position": [1, 2], "orientation": {"w":1,"x":0,"y":0,"z":0}, "tool": "open"}})"),
               "/transitions/0/update/pose/position");
  expect_error(minimal(R"({"kind": "absolute", "pose": {"position": [1, 2, 3], "orientation": {"w":1,"x":0,"y":0,"z":0}, "tool": "ajar"}})"),
               "/transitions/0/update/pose/tool");
  expect_error(minimal("{}", R"(, "colour": "red")"), "unknown key 'colour'");
  expect_error(R"({"format": "ersa-program", "version": 2})", "unsupported version 2");
  expect_error(R"([1, 2, 3])", "expected an object");
  expect_error(R"({"format": "ersa-program", "version": 1, "variables": 0, "initial_state": "a", "states": [{"name": "a"}, {"name": "a"}], "transitions": []})",
               "duplicate state name");
}

TEST(ProgramJson, NonUnitQuaternionAndNaN) {
  expect_error(minimal(R"({"kind": "absolute", "pose": {"position": [1, 2, 3], "orientation": {"w":1,"x":1,"y":0,"z":0}, "tool": "open"}})"),
               "not unit");
  // JSON has no NaN literal: a NaN can only arrive as a syntax error or as a huge exponent.
  expect_error(minimal(R"({"kind": "absolute", "pose": {"position": [NaN, 2, 3], "orientation": {"w":1,"x":0,"y":0,"z":0}, "tool": "open"}})"),
               "malformed JSON");
  expect_error(minimal(R"({"kind": "absolute", "pose": {"position": [1e999, 2, 3], "orientation": {"w":1,"x":0,"y":0,"z":0}, "tool": "open"}})"),
               "test.json");
}

TEST(ProgramJson, UnknownStateReferencesAreKeptForTheValidator) {
  std::string text = minimal();
  text.replace(text.find(R"("to": "b")"), 9, R"("to": "zz")");
  auto p = parse_program_json(text);
  ASSERT_TRUE(p) << p.error().message;
  auto ds = validate(*p);
  ASSERT_TRUE(has_errors(ds));
  bool named = false;
  for (const auto& d : ds) named = named || (d.code == diag::kMissingState && d.message.find("zz") != std::string::npos);
  EXPECT_TRUE(named);
  EXPECT_NE(program_to_json(*p).find("\"zz\""), std::string::npos);  // written back as it was
}

// A light fuzz: random byte edits of a valid file never crash and always give a value or an error.
TEST(ProgramJson, RandomEditsNeverCrash) {
  const std::string base = read(kReference);
  std::mt19937_64 rng(7);
  const std::string alphabet = "{}[]\":,0123456789.eE-+ abcxyzntruefalsl\n";
  int rejected = 0;
  for (int i = 0; i < 1500; ++i) {
    std::string s = base;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const size_t at = rng() % s.size();
      switch (rng() % 3) {
        case 0: s[at] = alphabet[rng() % alphabet.size()]; break;
        case 1: s.erase(at, 1 + rng() % 8); break;
        default: s.insert(at, 1, alphabet[rng() % alphabet.size()]); break;
      }
    }
    auto p = parse_program_json(s, "fuzz.json");
    if (!p) {
      ++rejected;
      EXPECT_FALSE(p.error().message.empty());
    } else {
      (void)validate(*p);
    }
  }
  EXPECT_GT(rejected, 1000);
}
