// ersa questionnaire score QUESTIONNAIRE.yaml ANSWERS.csv [-o SCORES.csv]
// ersa questionnaire check QUESTIONNAIRE.yaml
#include <iostream>

#include "cli_common.hpp"
#include "config/fields_yaml.hpp"
#include "lab/questionnaire.hpp"

namespace ersa::cli {

void add_questionnaire(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand("questionnaire",
                                  "Questionnaires as data files (docs/formats/questionnaire.md; SUS and the raw NASA-TLX in\n"
                                  "scenarios/questionnaires/): score a CSV of answers, e.g. from paper forms, or check a file.");
  app->require_subcommand(1);
  struct Options {
    std::string questionnaire, answers, out;
  };
  auto o = std::make_shared<Options>();
  auto* score = app->add_subcommand("score",
                                    "Score ANSWERS.csv (a 'participant' column and one column per item; an empty cell is an\n"
                                    "unanswered item) by the questionnaire's rules; writes one row per participant: participant,\n"
                                    "the total (column ID), each subscale (ID_SUBSCALE) and the number of missing items (ID_missing).\n"
                                    "A score the missing-item rule does not allow is an empty cell.");
  score->add_option("questionnaire", o->questionnaire, "questionnaire YAML")->required();
  score->add_option("answers", o->answers, "answers CSV")->required();
  score->add_option("-o,--output", o->out, "write the scores here instead of stdout");
  auto* check = app->add_subcommand("check", "Load a questionnaire file and print its items, scores and rules (exit 2 on an error).");
  check->add_option("questionnaire", o->questionnaire, "questionnaire YAML")->required();
  cmd.app = app;
  cmd.run = [o, score, check]() {
    const char* me = "ersa questionnaire: ";
    auto q = lab::load_questionnaire_file(o->questionnaire);
    if (!q) return std::cerr << me << q.error().message << "\n", kExitUsage;
    if (check->parsed()) {
      std::cout << q->id << ": " << q->title << "\n  " << q->items.size() << " items on " << lab::format_score(q->scale.min) << ".."
                << lab::format_score(q->scale.max) << " (step " << lab::format_score(q->scale.step) << ")\n  scores:";
      for (const auto& c : q->score_columns()) std::cout << " " << c;
      std::cout << "\n  scoring rule: " << fields::enum_name(q->rule_source) << (q->rule_note.empty() ? "" : " (" + q->rule_note + ")")
                << "\n  missing-item rule: " << fields::enum_name(q->missing) << ", " << fields::enum_name(q->missing_source) << "\n";
      return kExitOk;
    }
    std::string text;
    try {
      text = config::read_text_file(o->answers, "answers");
    } catch (const config::ConfigError& e) {
      return std::cerr << me << e.what() << "\n", kExitUsage;
    }
    auto rows = lab::score_csv(*q, text, o->answers);
    if (!rows) return std::cerr << me << rows.error().message << "\n", kExitUsage;
    const std::string csv = lab::scores_csv(*q, *rows);
    if (o->out.empty()) return std::cout << csv, kExitOk;
    return write_file_atomic(o->out, csv) ? kExitOk : kExitUsage;
    (void)score;
  };
}

ERSA_REGISTER_COMMAND(68, add_questionnaire);

}  // namespace ersa::cli
