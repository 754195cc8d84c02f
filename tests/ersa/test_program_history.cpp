// The program's versions (ersa/program_history.hpp): a version is kept only when the program
// changed, programs.jsonl reads back what was written, the version at a time, broken lines named.
#include "ersa_source_dir.hpp"
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ersa/program_history.hpp"
#include "ersa/program_json.hpp"

namespace ersa {
namespace {

namespace fs = std::filesystem;

Program shipped() {
  auto p = load_program_file(std::string(ERSA_SOURCE_DIR) + "/scenarios/programs/dip_or_place.json");
  if (!p) throw std::runtime_error(p.error().message);
  return *p;
}

// The shipped program cut to its first n transitions (and the states they use).
Program first_transitions(std::size_t n) {
  ProgramSpec s = shipped().spec();
  s.transitions.resize(n);
  return Program(s);
}

std::string temp_file(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("ersa_history_" + name + ".jsonl");
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace

TEST(ProgramHistory, AVersionIsKeptOnlyWhenTheProgramChanged) {
  std::vector<ProgramVersion> h;
  EXPECT_TRUE(add_program_version(h, 0.0, first_transitions(0)));
  EXPECT_FALSE(add_program_version(h, 1.0, first_transitions(0))) << "the same program again (a run, a branch)";
  EXPECT_TRUE(add_program_version(h, 2.0, first_transitions(1)));
  EXPECT_TRUE(add_program_version(h, 3.0, first_transitions(0))) << "an undo is a new version";
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[1].t, 2.0);
  EXPECT_EQ(h[1].program.transitions().size(), 1u);
}

TEST(ProgramHistory, TheFileReadsBackWhatWasWrittenAndTheVersionAtATime) {
  std::vector<ProgramVersion> h;
  add_program_version(h, 0.5, first_transitions(0));
  add_program_version(h, 4.25, first_transitions(3));
  add_program_version(h, 9.0, shipped());
  std::string text;
  for (const auto& v : h) text += program_version_line(v) + "\n";
  auto back = read_program_history_file(temp_file("roundtrip", text));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ((*back)[i].t, h[i].t);
    EXPECT_EQ(program_to_json((*back)[i].program), program_to_json(h[i].program)) << "version " << i;
  }
  EXPECT_EQ(version_at(*back, 0.0), 0u) << "before the first: the first";
  EXPECT_EQ(version_at(*back, 4.2), 0u);
  EXPECT_EQ(version_at(*back, 4.25), 1u) << "a version is in force from its own time";
  EXPECT_EQ(version_at(*back, 8.0), 1u);
  EXPECT_EQ(version_at(*back, 100.0), 2u);
}

TEST(ProgramHistory, BrokenLinesAreRefusedNamingTheLineAndField) {
  const std::string ok = program_version_line({1.0, first_transitions(1)});
  const std::string later = program_version_line({2.0, first_transitions(2)});
  struct Case {
    std::string name, text, expected;
  };
  std::string deep(200, '[');
  const std::vector<Case> cases = {
      {"back", later + "\n" + ok + "\n", ":2: t: before the previous version's"},
      {"not_object", ok + "\n[1, 2]\n", ":2: not a JSON object"},
      {"no_t", R"({"program": {}})" "\n", ":1: t: expected a number"},
      {"unknown", ok.substr(0, ok.size() - 1) + R"(,"extra":1})" "\n", ":1: extra: unknown field"},
      {"no_program", R"({"t": 1})" "\n", ":1: program: expected a program"},
      {"bad_program", R"({"t": 1, "program": {"format": "ersa-program", "version": 1}})" "\n", ":1: program"},
      {"deep", R"({"t": 1, "program": )" + deep + "\n", ":1: arrays/objects nested deeper than"},
  };
  for (const auto& c : cases) {
    auto r = read_program_history_file(temp_file(c.name, c.text));
    ASSERT_FALSE(r) << c.name << ": accepted";
    EXPECT_NE(r.error().message.find(c.expected), std::string::npos) << c.name << ": " << r.error().message;
    EXPECT_NE(r.error().message.find("ersa_history_" + c.name + ".jsonl"), std::string::npos) << r.error().message;
  }
  EXPECT_FALSE(read_program_history_file("/nonexistent/programs.jsonl"));
}

}  // namespace ersa
