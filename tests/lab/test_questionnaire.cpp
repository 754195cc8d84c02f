// Questionnaire files and their scoring: SUS and the raw NASA-TLX against values computed by hand
// from their published rules, the missing-item rules, and the errors of files and answers.
#include <gtest/gtest.h>

#include "ersa_source_dir.hpp"
#include "lab/questionnaire.hpp"

namespace {

using ersa::lab::Questionnaire;

Questionnaire load(const std::string& rel) {
  auto q = ersa::lab::load_questionnaire_file(std::string(ERSA_SOURCE_DIR) + "/" + rel);
  EXPECT_TRUE(q) << (q ? "" : q.error().message);
  return *q;
}

std::optional<double> at(const ersa::lab::ScoredRow& r, const std::string& c) { return r.scores.at(c); }

TEST(Questionnaire, SusScoresAsBrookeByHand) {
  const Questionnaire q = load("scenarios/questionnaires/sus.yaml");
  ASSERT_EQ(q.items.size(), 10u);
  const std::string csv =
      "participant,sus01,sus02,sus03,sus04,sus05,sus06,sus07,sus08,sus09,sus10\n"
      "best,5,1,5,1,5,1,5,1,5,1\n"     // every odd item 4, every even item 4: 40 * 2.5
      "worst,1,5,1,5,1,5,1,5,1,5\n"    // 0
      "p3,3,3,4,1,2,5,5,2,3,4\n"       // odd 2+3+1+4+2 = 12, even 2+4+0+3+1 = 10: 22 * 2.5
      "p4,3,3,4,1,,5,5,2,3,4\n";       // sus05 unanswered: the centre point 3 (2 instead of 1)
  auto rows = ersa::lab::score_csv(q, csv, "answers.csv");
  ASSERT_TRUE(rows) << rows.error().message;
  ASSERT_EQ(rows->size(), 4u);
  EXPECT_EQ(at((*rows)[0], "sus"), 100.0);
  EXPECT_EQ(at((*rows)[1], "sus"), 0.0);
  EXPECT_EQ(at((*rows)[2], "sus"), 55.0);
  EXPECT_EQ(at((*rows)[3], "sus"), 57.5);
  EXPECT_EQ(at((*rows)[3], "sus_missing"), 1.0);
  EXPECT_EQ(ersa::lab::scores_csv(q, *rows), "participant,sus,sus_missing\nbest,100,0\nworst,0,0\np3,55,0\np4,57.5,1\n");
}

TEST(Questionnaire, RawTlxIsTheMeanOfTheSixRatings) {
  const Questionnaire q = load("scenarios/questionnaires/nasa_tlx.yaml");
  const std::string csv =
      "participant,mental,physical,temporal,performance,effort,frustration\n"
      "a,70,20,55,30,65,40\n"   // (70+20+55+30+65+40) / 6 = 280 / 6
      "b,50,50,50,50,50,50\n"
      "c,60,,50,50,50,50\n";    // physical left blank: no overall score, the other subscales stay
  auto rows = ersa::lab::score_csv(q, csv, "tlx.csv");
  ASSERT_TRUE(rows) << rows.error().message;
  EXPECT_DOUBLE_EQ(*at((*rows)[0], "nasa_tlx"), 280.0 / 6.0);
  EXPECT_EQ(at((*rows)[0], "nasa_tlx_mental"), 70.0);
  EXPECT_EQ(at((*rows)[0], "nasa_tlx_performance"), 30.0);
  EXPECT_EQ(at((*rows)[1], "nasa_tlx"), 50.0);
  EXPECT_FALSE(at((*rows)[2], "nasa_tlx").has_value());
  EXPECT_FALSE(at((*rows)[2], "nasa_tlx_physical").has_value());
  EXPECT_EQ(at((*rows)[2], "nasa_tlx_temporal"), 50.0);
  EXPECT_EQ(at((*rows)[2], "nasa_tlx_missing"), 1.0);
  const std::string out = ersa::lab::scores_csv(q, *rows);
  EXPECT_NE(out.find("\nc,,60,,50,50,50,50,1\n"), std::string::npos) << out;
}

TEST(Questionnaire, SubscalesReverseItemsAndProrating) {
  const Questionnaire q = load("tests/lab/data/quesi_like.yaml");
  ersa::lab::Answers a{{"w1", 4}, {"w2", 2}, {"z1", 5}, {"z2", std::nullopt}, {"l1", 2}};
  const auto s = ersa::lab::score(q, a);
  EXPECT_EQ(s.at("quesi_W"), 3.0);
  EXPECT_EQ(s.at("quesi_Z"), 5.0);   // one item missing, prorated: the answered one's value
  EXPECT_EQ(s.at("quesi_L"), 4.0);   // reverse-keyed: 1 + 5 - 2
  EXPECT_EQ(s.at("quesi"), 15.0 / 4.0);  // (4 + 2 + 5 + 4) / 4 answered
  a["w1"] = std::nullopt;
  a["w2"] = std::nullopt;  // two missing of the total, and both of W: more than max_missing 1
  const auto t = ersa::lab::score(q, a);
  EXPECT_FALSE(t.at("quesi").has_value());
  EXPECT_FALSE(t.at("quesi_W").has_value());
}

std::string error_of(const Questionnaire& q, const std::string& csv) {
  auto r = ersa::lab::score_csv(q, csv, "a.csv");
  return r ? "" : r.error().message;
}

TEST(Questionnaire, AnswersErrorsNameFileLineAndColumn) {
  const Questionnaire sus = load("scenarios/questionnaires/sus.yaml");
  const std::string h = "participant,sus01,sus02,sus03,sus04,sus05,sus06,sus07,sus08,sus09,sus10\n";
  EXPECT_EQ(error_of(sus, h + "p1,5,1,5,1,6,1,5,1,5,1\n"), "a.csv:2:12: item sus05: 6 is outside the scale 1..5");
  EXPECT_EQ(error_of(sus, h + "p1,5,1,5,1,2.5,1,5,1,5,1\n"), "a.csv:2:12: item sus05: 2.5 is not on the scale 1..5 in steps of 1");
  EXPECT_EQ(error_of(sus, h + "p1,5,1,5,1,x,1,5,1,5,1\n"), "a.csv:2:12: item sus05: 'x' is not a number");
  EXPECT_EQ(error_of(sus, "participant,sus01,sus02,sus03,sus04,sus05,sus06,sus07,sus08,sus09\np1,1,1,1,1,1,1,1,1,1\n"),
            "a.csv:1: missing column 'sus10' (item of questionnaire sus; an unanswered item is an empty cell)");
  EXPECT_NE(error_of(sus, "participant,sus01,sus11\n").find("a.csv:1:19: column 'sus11' is no item"), std::string::npos);
  EXPECT_EQ(error_of(sus, "sus01\n"), "a.csv:1: no 'participant' column");
  EXPECT_EQ(error_of(sus, h + "p1,5,1,5,1,5,1,5,1,5,1\np1,5,1,5,1,5,1,5,1,5,1\n"), "a.csv:3:1: participant 'p1' appears twice");
  EXPECT_EQ(error_of(sus, h + "p1,5,1\n"), "a.csv:2: 3 cells, the header has 11");
  const Questionnaire tlx = load("scenarios/questionnaires/nasa_tlx.yaml");
  EXPECT_EQ(error_of(tlx, "participant,mental,physical,temporal,performance,effort,frustration\np,52,0,0,0,0,0\n"),
            "a.csv:2:3: item mental: 52 is not on the scale 0..100 in steps of 5");
}

std::string load_error(const std::string& yaml) {
  auto q = ersa::lab::load_questionnaire_string(yaml, "q.yaml");
  return q ? "" : q.error().message;
}

TEST(Questionnaire, FileErrorsNameLineAndField) {
  const std::string head = "version: 1\nid: q\ntitle: Q\nscale: {min: 1, max: 5}\n";
  const std::string tail = "score: {source: lab}\nmissing: {rule: none, source: lab}\n";
  EXPECT_EQ(load_error(head + "items:\n  - {id: a, text: A}\n" + tail), "");
  EXPECT_NE(load_error(head + "items:\n  - {id: a, text: A}\nsubscales:\n  - {id: s, items: [a, b]}\n" + tail)
                .find("q.yaml:8:24: subscales[0].items[1]"),
            std::string::npos);
  EXPECT_NE(load_error(head + "items:\n  - {id: a, text: A}\nsubscales:\n  - {id: s, items: [a, b]}\n" + tail)
                .find("subscales[0].items[1]: no item 'b'"),
            std::string::npos);
  EXPECT_NE(load_error(head + "items:\n  - {id: a, text: A}\n  - {id: a, text: B}\n" + tail).find("duplicate item id 'a'"), std::string::npos);
  EXPECT_NE(load_error(head + "items:\n  - {id: a, txt: A}\n" + tail).find("q.yaml:6:"), std::string::npos);
  EXPECT_NE(load_error("version: 1\nid: q\ntitle: Q\nscale: {min: 5, max: 1}\nitems:\n  - {id: a, text: A}\n" + tail).find("scale.max"),
            std::string::npos);
  EXPECT_NE(load_error(head + "items:\n  - {id: a, text: A}\nscore: {source: lab}\nmissing: {rule: sometimes, source: lab}\n").find("q.yaml:8:"),
            std::string::npos);
}

}  // namespace
