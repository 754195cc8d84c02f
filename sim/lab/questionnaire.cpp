#include "lab/questionnaire.hpp"

#include <charconv>
#include <cmath>
#include <regex>
#include <set>

#include "config/fields_yaml.hpp"
#include "ersa/csv.hpp"

namespace ersa::lab {
namespace {

// The file as written (docs/formats/questionnaire.md), declared once.
struct ScaleFile {
  double min = 1, max = 5, step = 1;
  std::string low, high;
  template <class V>
  void describe(V& v) {
    v("min", min, {.min = -1e6, .max = 1e6, .required = true, .doc = "lowest answer"});
    v("max", max, {.min = -1e6, .max = 1e6, .required = true, .doc = "highest answer"});
    v("step", step, {.min = 0, .min_open = true, .max = 1e6, .doc = "an answer is min + k * step"});
    v("low", low, {.doc = "the anchor's words at min"});
    v("high", high, {.doc = "the anchor's words at max"});
  }
};

struct ItemFile {
  std::string id, text, low, high;
  bool reverse = false;
  template <class V>
  void describe(V& v) {
    v("id", id, {.required = true, .doc = "the item's id: its column in an answers CSV"});
    v("text", text, {.required = true, .doc = "the statement or question shown"});
    v("reverse", reverse, {.doc = "reverse-keyed: scored as min + max - answer"});
    v("low", low, {.doc = "this item's anchor at min (default: the scale's)"});
    v("high", high, {.doc = "this item's anchor at max (default: the scale's)"});
  }
};

struct RuleFile {
  std::optional<Aggregate> aggregate;
  std::optional<bool> from_min;
  std::optional<double> factor, offset;
  template <class V>
  void describe(V& v) {
    v("aggregate", aggregate, {.doc = "sum | mean of the keyed item values"});
    v("from_min", from_min, {.doc = "subtract the scale's min from each keyed value first"});
    v("factor", factor, {.min = -1e6, .max = 1e6, .doc = "the aggregate is multiplied by this"});
    v("offset", offset, {.min = -1e6, .max = 1e6, .doc = "and this is added"});
  }
};

struct SubscaleFile {
  std::string id, title;
  std::vector<std::string> items;
  RuleFile score;
  template <class V>
  void describe(V& v) {
    v("id", id, {.required = true, .doc = "the subscale's id: its score column is QUESTIONNAIRE_SUBSCALE"});
    v("title", title, {.doc = "its name"});
    v("items", items, {.required = true, .doc = "ids of its items"});
    v("score", score, {.doc = "how it is scored (default: the questionnaire's rule)"});
  }
};

struct ScoreFile {
  bool total = true;
  Aggregate aggregate = Aggregate::Mean;
  bool from_min = false;
  double factor = 1, offset = 0;
  RuleSource source = RuleSource::Lab;
  std::string note;
  template <class V>
  void describe(V& v) {
    v("total", total, {.doc = "a score over every item (column QUESTIONNAIRE)"});
    v("aggregate", aggregate, {.doc = "sum | mean of the keyed item values"});
    v("from_min", from_min, {.doc = "subtract the scale's min from each keyed value first"});
    v("factor", factor, {.min = -1e6, .max = 1e6, .doc = "the aggregate is multiplied by this"});
    v("offset", offset, {.min = -1e6, .max = 1e6, .doc = "and this is added"});
    v("source", source, {.required = true, .doc = "published (the questionnaire's own rule) | lab (the lab's choice)"});
    v("note", note, {.doc = "where the rule is published, or why the lab chose it"});
  }
};

struct MissingFile {
  MissingRule rule = MissingRule::None;
  int max_missing = 0;
  RuleSource source = RuleSource::Lab;
  std::string note;
  template <class V>
  void describe(V& v) {
    v("rule", rule, {.required = true, .doc = "none | midpoint | prorate"});
    v("max_missing", max_missing, {.min = 0, .max = 1000, .doc = "prorate: at most this many missing items per score"});
    v("source", source, {.required = true, .doc = "published | lab"});
    v("note", note, {.doc = "where the rule is published, or why the lab chose it"});
  }
};

struct QuestionnaireFile {
  int version = 1;
  std::string id, title, instructions, citation;
  ScaleFile scale;
  std::vector<ItemFile> items;
  std::vector<SubscaleFile> subscales;
  ScoreFile score;
  MissingFile missing;
  template <class V>
  void describe(V& v) {
    v("version", version, {.min = 1, .max = 1, .required = true, .doc = "format version"});
    v("id", id, {.required = true, .doc = "short name: the prefix of the score columns"});
    v("title", title, {.required = true, .doc = "shown above the items"});
    v("instructions", instructions, {.doc = "shown before the items"});
    v("citation", citation, {.doc = "where the questionnaire is published"});
    v("scale", scale, {.required = true, .doc = "the answers' scale, the same for every item"});
    v("items", items, {.required = true, .doc = "the items, in the order shown"});
    v("subscales", subscales, {.doc = "scores over parts of the items"});
    v("score", score, {.required = true, .doc = "the scoring rule"});
    v("missing", missing, {.required = true, .doc = "the missing-item rule"});
  }
};

constexpr std::size_t kMaxItems = 500;
constexpr std::size_t kMaxRows = 100000;

bool valid_id(const std::string& s) {
  static const std::regex re("[A-Za-z][A-Za-z0-9_]{0,39}");
  return std::regex_match(s, re);
}

ScoreRule rule_with(const ScoreRule& base, const RuleFile& f) {
  ScoreRule r = base;
  if (f.aggregate) r.aggregate = *f.aggregate;
  if (f.from_min) r.from_min = *f.from_min;
  if (f.factor) r.factor = *f.factor;
  if (f.offset) r.offset = *f.offset;
  return r;
}

// The score of one item set under the missing rule.
std::optional<double> score_of(const Questionnaire& q, const std::vector<std::string>& items, const ScoreRule& rule,
                               const Answers& answers) {
  const double origin = rule.from_min ? q.scale.min : 0.0;
  double sum = 0;
  int answered = 0, missing = 0;
  for (const auto& id : items) {
    const Item* it = q.item(id);
    const auto a = answers.find(id);
    if (a == answers.end() || !a->second) {
      ++missing;
      if (q.missing == MissingRule::Midpoint) sum += 0.5 * (q.scale.min + q.scale.max) - origin;
      continue;
    }
    const double keyed = it->reverse ? q.scale.min + q.scale.max - *a->second : *a->second;
    sum += keyed - origin;
    ++answered;
  }
  const int n = static_cast<int>(items.size());
  if (missing > 0) {
    if (q.missing == MissingRule::None) return std::nullopt;
    if (q.missing == MissingRule::Prorate) {
      if (missing > q.max_missing || answered == 0) return std::nullopt;
      sum *= static_cast<double>(n) / answered;  // the answered items' mean stands for the missing ones
    }
  }
  const double agg = rule.aggregate == Aggregate::Sum ? sum : sum / n;
  return rule.factor * agg + rule.offset;
}

}  // namespace

const Item* Questionnaire::item(const std::string& id) const {
  for (const auto& i : items)
    if (i.id == id) return &i;
  return nullptr;
}

std::vector<std::string> Questionnaire::score_columns() const {
  std::vector<std::string> c;
  if (total) c.push_back(id);
  for (const auto& s : subscales) c.push_back(id + "_" + s.id);
  c.push_back(id + "_missing");
  return c;
}

ersa::Expected<Questionnaire> load_questionnaire_string(const std::string& text, const std::string& file) {
  try {
    config::YamlReader r(file);
    QuestionnaireFile f;
    r.read(config::parse_yaml(text, file), f);
    Questionnaire q;
    q.file = file;
    if (!valid_id(f.id)) r.fail(r.mark_of("id"), "id", "'" + f.id + "' is not an id (a letter, then letters, digits or _; at most 40)");
    q.id = f.id, q.title = f.title, q.instructions = f.instructions, q.citation = f.citation;
    if (!(f.scale.min < f.scale.max)) r.fail(r.mark_of("scale.max"), "scale.max", "must be above scale.min");
    const double steps = (f.scale.max - f.scale.min) / f.scale.step;
    if (std::abs(steps - std::round(steps)) > 1e-9 || steps > 1000)
      r.fail(r.mark_of("scale.step"), "scale.step", "(max - min) / step must be a whole number of at most 1000 steps");
    q.scale = {f.scale.min, f.scale.max, f.scale.step, f.scale.low, f.scale.high};
    if (f.items.empty() || f.items.size() > kMaxItems)
      r.fail(r.mark_of("items"), "items", "must list 1 to " + std::to_string(kMaxItems) + " items");
    std::set<std::string> ids;
    for (std::size_t i = 0; i < f.items.size(); ++i) {
      const auto& it = f.items[i];
      const std::string field = "items[" + std::to_string(i) + "].id";
      if (!valid_id(it.id)) r.fail(r.mark_of(field), field, "'" + it.id + "' is not an id (a letter, then letters, digits or _)");
      if (it.id == "participant") r.fail(r.mark_of(field), field, "'participant' is the answers CSV's own column");
      if (!ids.insert(it.id).second) r.fail(r.mark_of(field), field, "duplicate item id '" + it.id + "'");
      q.items.push_back({it.id, it.text, it.reverse, it.low, it.high});
    }
    q.total = f.score.total;
    q.rule = {f.score.aggregate, f.score.from_min, f.score.factor, f.score.offset};
    q.rule_source = f.score.source;
    q.rule_note = f.score.note;
    std::set<std::string> sub_ids;
    for (std::size_t s = 0; s < f.subscales.size(); ++s) {
      const auto& sf = f.subscales[s];
      const std::string base = "subscales[" + std::to_string(s) + "]";
      if (!valid_id(sf.id)) r.fail(r.mark_of(base + ".id"), base + ".id", "'" + sf.id + "' is not an id");
      if (sf.id == "missing" || !sub_ids.insert(sf.id).second)
        r.fail(r.mark_of(base + ".id"), base + ".id", "duplicate or reserved subscale id '" + sf.id + "'");
      if (sf.items.empty()) r.fail(r.mark_of(base + ".items"), base + ".items", "must name at least one item");
      std::set<std::string> seen;
      for (std::size_t k = 0; k < sf.items.size(); ++k) {
        const std::string field = base + ".items[" + std::to_string(k) + "]";
        if (!ids.count(sf.items[k])) r.fail(r.mark_of(field), field, "no item '" + sf.items[k] + "'");
        if (!seen.insert(sf.items[k]).second) r.fail(r.mark_of(field), field, "item '" + sf.items[k] + "' named twice");
      }
      q.subscales.push_back({sf.id, sf.title, sf.items, rule_with(q.rule, sf.score)});
    }
    if (!q.total && q.subscales.empty()) r.fail(r.mark_of("score.total"), "score.total", "no total and no subscales: nothing to score");
    q.missing = f.missing.rule;
    q.max_missing = f.missing.max_missing;
    q.missing_source = f.missing.source;
    if (q.missing == MissingRule::Prorate && q.max_missing == 0)
      r.fail(r.mark_of("missing.max_missing"), "missing.max_missing", "prorate needs max_missing >= 1");
    return q;
  } catch (const config::ConfigError& e) {
    return ersa::Error{e.what()};
  }
}

ersa::Expected<Questionnaire> load_questionnaire_file(const std::string& path) {
  try {
    return load_questionnaire_string(config::read_text_file(path, "questionnaire"), path);
  } catch (const config::ConfigError& e) {
    return ersa::Error{e.what()};
  }
}

std::string answer_error(const Questionnaire& q, const std::string& item, double v) {
  if (!q.item(item)) return "no item '" + item + "' in questionnaire " + q.id;
  const auto range = format_score(q.scale.min) + ".." + format_score(q.scale.max);
  if (!std::isfinite(v) || v < q.scale.min - 1e-9 || v > q.scale.max + 1e-9)
    return "item " + item + ": " + format_score(v) + " is outside the scale " + range;
  const double k = (v - q.scale.min) / q.scale.step;
  if (std::abs(k - std::round(k)) > 1e-9)
    return "item " + item + ": " + format_score(v) + " is not on the scale " + range + " in steps of " + format_score(q.scale.step);
  return {};
}

std::map<std::string, std::optional<double>> score(const Questionnaire& q, const Answers& answers) {
  std::map<std::string, std::optional<double>> out;
  std::vector<std::string> all;
  int missing = 0;
  for (const auto& it : q.items) {
    all.push_back(it.id);
    const auto a = answers.find(it.id);
    if (a == answers.end() || !a->second) ++missing;
  }
  if (q.total) out[q.id] = score_of(q, all, q.rule, answers);
  for (const auto& s : q.subscales) out[q.id + "_" + s.id] = score_of(q, s.items, s.rule, answers);
  out[q.id + "_missing"] = missing;
  return out;
}

ersa::Expected<std::vector<ScoredRow>> score_csv(const Questionnaire& q, const std::string& text, const std::string& name) {
  auto rows = csv::split(text, name, kMaxRows);
  if (!rows) return rows.error();
  if (rows->empty()) return ersa::Error{name + ": empty: expected a header with 'participant' and one column per item"};
  const csv::Row& header = rows->front();
  auto at = [&](const csv::Row& r, const csv::Cell& c) {
    return name + ":" + std::to_string(r.line) + ":" + std::to_string(c.col) + ": ";
  };
  int pcol = -1;
  std::map<int, std::string> item_of;  // column -> item
  std::set<std::string> seen;
  for (std::size_t i = 0; i < header.cells.size(); ++i) {
    const auto& c = header.cells[i];
    if (!seen.insert(c.text).second) return ersa::Error{at(header, c) + "column '" + c.text + "' appears twice"};
    if (c.text == "participant") pcol = static_cast<int>(i);
    else if (q.item(c.text)) item_of[static_cast<int>(i)] = c.text;
    else return ersa::Error{at(header, c) + "column '" + c.text + "' is no item of questionnaire " + q.id + " (" + q.file + ")"};
  }
  if (pcol < 0) return ersa::Error{name + ":" + std::to_string(header.line) + ": no 'participant' column"};
  for (const auto& it : q.items)
    if (!seen.count(it.id))
      return ersa::Error{name + ":" + std::to_string(header.line) + ": missing column '" + it.id + "' (item of questionnaire " + q.id +
                         "; an unanswered item is an empty cell)"};
  std::vector<ScoredRow> out;
  std::set<std::string> participants;
  for (std::size_t k = 1; k < rows->size(); ++k) {
    const csv::Row& r = (*rows)[k];
    if (r.cells.size() != header.cells.size())
      return ersa::Error{name + ":" + std::to_string(r.line) + ": " + std::to_string(r.cells.size()) + " cells, the header has " +
                         std::to_string(header.cells.size())};
    ScoredRow row;
    row.participant = r.cells[pcol].text;
    if (row.participant.empty() || row.participant.find_first_of(",\"") != std::string::npos)
      return ersa::Error{at(r, r.cells[pcol]) + "participant '" + row.participant + "': empty, or with a comma or a quote"};
    if (!participants.insert(row.participant).second)
      return ersa::Error{at(r, r.cells[pcol]) + "participant '" + row.participant + "' appears twice"};
    Answers answers;
    for (const auto& [col, item] : item_of) {
      const auto& c = r.cells[col];
      if (c.text.empty()) {
        answers[item] = std::nullopt;
        continue;
      }
      const auto v = csv::parse_number(c.text);
      if (!v) return ersa::Error{at(r, c) + "item " + item + ": '" + c.text + "' is not a number"};
      if (const std::string e = answer_error(q, item, *v); !e.empty()) return ersa::Error{at(r, c) + e};
      answers[item] = *v;
    }
    row.scores = score(q, answers);
    out.push_back(std::move(row));
  }
  return out;
}

std::string format_score(const std::optional<double>& v) {
  if (!v) return {};
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, *v);
  return std::string(buf, p);
}

std::string scores_csv(const Questionnaire& q, const std::vector<ScoredRow>& rows) {
  std::string s = "participant";
  const auto cols = q.score_columns();
  for (const auto& c : cols) s += "," + c;
  s += "\n";
  for (const auto& r : rows) {
    s += r.participant;
    for (const auto& c : cols) {
      const auto it = r.scores.find(c);
      s += "," + (it == r.scores.end() ? std::string() : format_score(it->second));
    }
    s += "\n";
  }
  return s;
}

}  // namespace ersa::lab
