// Questionnaires as data files (docs/formats/questionnaire.md): items on one scale, reverse-keyed
// items, subscales, the scoring rule and the missing-item rule. `ersa lab` shows them after the
// task and scores each participant's answers as they are given; `ersa questionnaire score` scores a
// CSV of answers (paper forms). scenarios/questionnaires/ ships SUS and the raw NASA-TLX.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ersa/expected.hpp"

namespace ersa::lab {

// How an item set's keyed values become one number: their sum or their mean, times `factor`.
enum class Aggregate { Sum, Mean };
constexpr auto enum_table(Aggregate) { return std::array{std::pair{Aggregate::Sum, "sum"}, std::pair{Aggregate::Mean, "mean"}}; }
// What a missing answer does to a score: none (no score), midpoint (counts as the scale's middle),
// prorate (the answered items stand for all, if at most `max_missing` are missing).
enum class MissingRule { None, Midpoint, Prorate };
constexpr auto enum_table(MissingRule) {
  return std::array{std::pair{MissingRule::None, "none"}, std::pair{MissingRule::Midpoint, "midpoint"},
                    std::pair{MissingRule::Prorate, "prorate"}};
}
// Whose the scoring rule is: the questionnaire's published one, or the lab's own choice.
enum class RuleSource { Published, Lab };
constexpr auto enum_table(RuleSource) {
  return std::array{std::pair{RuleSource::Published, "published"}, std::pair{RuleSource::Lab, "lab"}};
}

struct Scale {
  double min = 1, max = 5, step = 1;  // an answer is min + k * step, up to max
  std::string low, high;              // the anchors' words at min and max
};

struct Item {
  std::string id, text;
  bool reverse = false;   // reverse-keyed: scored as min + max - answer
  std::string low, high;  // anchors of this item (empty: the scale's)
};

// A score over a set of items: keyed values, minus the scale's min when `from_min`, aggregated,
// times `factor`, plus `offset`.
struct ScoreRule {
  Aggregate aggregate = Aggregate::Mean;
  bool from_min = false;
  double factor = 1, offset = 0;
};

struct Subscale {
  std::string id, title;
  std::vector<std::string> items;
  ScoreRule rule;  // the questionnaire's unless the file gives one
};

struct Questionnaire {
  std::string file;  // as loaded (for messages)
  std::string id, title, instructions, citation;
  Scale scale;
  std::vector<Item> items;
  std::vector<Subscale> subscales;
  bool total = true;  // a score over every item (column `ID`)
  ScoreRule rule;
  RuleSource rule_source = RuleSource::Lab;
  std::string rule_note;  // where the published rule is, or what the lab decided
  MissingRule missing = MissingRule::None;
  int max_missing = 0;  // prorate: per score
  RuleSource missing_source = RuleSource::Lab;

  const Item* item(const std::string& id) const;
  // The score columns, in order: ID (when total), ID_SUBSCALE..., ID_missing.
  std::vector<std::string> score_columns() const;
};

ersa::Expected<Questionnaire> load_questionnaire_file(const std::string& path);
ersa::Expected<Questionnaire> load_questionnaire_string(const std::string& yaml, const std::string& file_name);

// An item's answer (nullopt: not answered).
using Answers = std::map<std::string, std::optional<double>>;

// Why `value` is not an answer to the item (empty: it is one): outside the scale or off its steps.
std::string answer_error(const Questionnaire& q, const std::string& item, double value);

// The scores of one participant's answers, by score_columns() (nullopt: no score by the missing
// rule). Answers must be valid (answer_error); unanswered or absent items are missing.
std::map<std::string, std::optional<double>> score(const Questionnaire& q, const Answers& answers);

// Scoring a CSV of answers: a `participant` column and one column per item (empty cell: not
// answered). Returns the scores as CSV (participant, then score_columns()), or an error naming the
// file, line and column (an unknown or missing column, an answer outside the scale, a duplicate).
struct ScoredRow {
  std::string participant;
  std::map<std::string, std::optional<double>> scores;
};
ersa::Expected<std::vector<ScoredRow>> score_csv(const Questionnaire& q, const std::string& csv_text, const std::string& csv_name);
std::string scores_csv(const Questionnaire& q, const std::vector<ScoredRow>& rows);

// Shortest text that reads back as the same double; empty for nullopt.
std::string format_score(const std::optional<double>& v);

}  // namespace ersa::lab
