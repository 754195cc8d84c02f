// ersa lab PROTOCOL.yaml --out DIR --participant N [--port 8080] [--bind 127.0.0.1]
//          [--participant-key K] [--researcher-key K] [--quit-after S] [--seed N]
// One participant of a study with real people (docs/lab.md): the protocol's pages and the training
// page for the participant, the researcher's console, and the rows that `ersa study` writes.
#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "batch/participant_row.hpp"
#include "batch/score.hpp"
#include "cli_common.hpp"
#include "config/fields_yaml.hpp"
#include "ersa/csv.hpp"
#include "data/data_dir.hpp"
#include "lab/lab_session.hpp"
#include "operator/plan.hpp"
#include "operator/virtual_operator.hpp"
#include "study/cell_run.hpp"
#include "study/cell_views.hpp"
#include "study/configuration.hpp"
#include "study/pacu.hpp"
#include "study/result_json.hpp"
#include "study/schedule.hpp"
#include "system_settings.hpp"
#include "train/server.hpp"
#include "train/train_session.hpp"
#include "train/tutorial.hpp"
#include "task/scenario_yaml.hpp"

namespace ersa::cli {
namespace {
namespace fs = std::filesystem;
std::atomic<bool> g_lab_stop{false};
void on_lab_signal(int) { g_lab_stop = true; }

// A page key: 128 bits from the system's random source, as hex.
std::string new_key() {
  std::random_device rd;
  std::string s;
  static const char* hex = "0123456789abcdef";
  for (int i = 0; i < 32; ++i) s.push_back(hex[rd() & 15u]);
  return s;
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream f(path);
  if (!f) return nullptr;
  auto j = nlohmann::json::parse(f, nullptr, false);
  return j.is_discarded() ? nlohmann::json(nullptr) : j;
}

// participant.json of a scored task: the columns of `ersa study`'s rows.
std::optional<batch::ParticipantRow> lab_row(const lab::LabProtocol& protocol, const std::string& pdir, int participant,
                                             std::uint64_t seed, std::uint64_t test_seed, std::string& error) {
  const nlohmann::json teach = read_json(pdir + "/teach/teach.json");
  if (!fs::exists(pdir + "/run/result.json") || !teach.is_object()) return std::nullopt;
  batch::ParticipantRow row;
  row.participant = participant;
  row.profile = "lab";
  row.condition = protocol.condition;
  row.seed = seed;
  row.test_seed = test_seed;
  row.status = "ok";
  row.hints = teach.value("hints", 0);
  row.undos = teach.value("undos", 0);
  row.teach_time_s = teach.value("teach_time_s", 0.0);
  if (teach.contains("hints_by_kind") && teach["hints_by_kind"].is_object())
    for (const auto& [k, v] : teach["hints_by_kind"].items())
      if (v.is_number_integer()) row.hints_by_kind[k] = v.get<int>();
  const nlohmann::json rec = read_json(pdir + "/lab.json");
  const std::string outcome = rec.is_object() ? rec.value("outcome", std::string()) : "";
  row.outcome = outcome == "time_limit" ? "time_limit" : outcome == "completed" ? "completed" : outcome.empty() ? "" : "gave_up";
  if (auto r = batch::read_result_json(pdir + "/run/result.json", study::Rubric::default_rubric(), row); !r) {
    const nlohmann::json res = read_json(pdir + "/run/result.json");
    row.status = "failed";
    row.failed_stage = "score";
    row.reason = res.is_object() && res.contains("error") && res["error"].is_string() ? res["error"].get<std::string>() : r.error().message;
    std::replace(row.reason.begin(), row.reason.end(), '"', '\'');  // participants.csv quotes cells, not quotes in them
    error = r.error().message;
  }
  return row;
}

// DIR/participants.csv: every scored participant's row with `ersa study`'s columns (the teaching
// errors are the simulator's annotations: empty for a person), then the questionnaires' scores.
bool write_participants_csv(const lab::LabProtocol& protocol, const std::string& dir) {
  std::vector<std::pair<batch::ParticipantRow, nlohmann::json>> rows;
  static const std::regex pname("p([0-9]{4})");
  std::smatch m;
  for (const auto& e : fs::directory_iterator(dir + "/participants")) {
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, m, pname)) continue;
    const nlohmann::json pj = read_json(e.path().string() + "/participant.json");
    if (!pj.is_object()) continue;
    try {
      rows.emplace_back(batch::row_from_json(pj), read_json(e.path().string() + "/questionnaires.json"));
    } catch (const std::exception& ex) {
      std::cerr << "ersa lab: " << e.path().string() << "/participant.json: " << ex.what() << "\n";
    }
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first.participant < b.first.participant; });
  std::vector<batch::ParticipantRow> plain;
  for (auto& r : rows) plain.push_back(r.first);
  const std::string base = batch::participants_csv(plain);
  std::vector<std::string> qcols;
  for (const auto& q : protocol.questionnaires)
    for (const auto& c : q.score_columns()) qcols.push_back(c);
  auto table = csv::split(base, "participants.csv", 1000000);
  if (!table) return std::cerr << "ersa lab: " << table.error().message << "\n", false;
  auto quoted = [](const std::string& c) { return c.find_first_of(",\"") == std::string::npos ? c : "\"" + c + "\""; };
  std::string out;
  std::vector<bool> blank;
  for (std::size_t k = 0; k < table->size(); ++k) {
    std::vector<std::string> cells;
    for (const auto& c : (*table)[k].cells) cells.push_back(c.text);
    if (k == 0) {
      for (const auto& c : cells) blank.push_back(c.rfind("errors_", 0) == 0);
      for (const auto& c : qcols) cells.push_back(c);
    } else {
      for (std::size_t i = 0; i < cells.size() && i < blank.size(); ++i)
        if (blank[i]) cells[i].clear();
      const nlohmann::json& qs = rows[k - 1].second;
      for (const auto& q : protocol.questionnaires)
        for (const auto& c : q.score_columns()) {
          const nlohmann::json* v = nullptr;
          if (qs.is_object() && qs.contains(q.id) && qs[q.id].contains("scores") && qs[q.id]["scores"].contains(c)) v = &qs[q.id]["scores"][c];
          cells.push_back(v && v->is_number() ? lab::format_score(v->get<double>()) : "");
        }
    }
    for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + quoted(cells[i]);
    out += "\n";
  }
  return write_file_atomic(dir + "/participants.csv", out);
}

}  // namespace

void add_lab(CLI::App& root, Command& cmd) {
  auto* app = root.add_subcommand(
      "lab",
      "One participant of a study with real people (docs/lab.md): serves the protocol (consent, introduction,\n"
      "tutorial, practice, the task with its time limit, questionnaires, thank-you) in the participant's page\n"
      "and the researcher's console, each behind its own key, and writes DIR/participants/pNNNN/ (what ersa\n"
      "teach writes in teach/, the task's score in run/, answers, scores, phases, notes) and DIR/participants.csv\n"
      "(ersa study's columns plus the questionnaires' scores). Started again on the same DIR and participant,\n"
      "it continues where the participant was. Ctrl-C stops it (what was given is already written).");
  struct Options {
    std::string protocol, out, bind = "127.0.0.1", participant_key, researcher_key, web_root;
    int participant = 0, port = 8080;
    std::uint64_t seed = 1;
    double quit_after = 0;
    std::optional<double> motion;
    bool check = false;
  };
  auto o = std::make_shared<Options>();
  app->add_option("protocol", o->protocol, "study protocol YAML (docs/formats/lab-protocol.md)")->required();
  app->add_option("-o,--out", o->out, "the study's directory (participants/ and participants.csv in it)")->required();
  app->add_option("-p,--participant", o->participant, "the participant's number, 1..9999 (the directory pNNNN)")->required();
  app->add_option("--port", o->port, "TCP port (0: any free port)")->capture_default_str();
  app->add_option("--bind", o->bind, "address to listen on (0.0.0.0: every interface, for participants on other machines)")
      ->capture_default_str();
  app->add_option("--participant-key", o->participant_key, "the participant page's key (default: a new random one)");
  app->add_option("--researcher-key", o->researcher_key, "the console's key (default: a new random one)");
  app->add_option("-s,--seed", o->seed, "perception seed (session header)")->capture_default_str();
  app->add_option("--web-root", o->web_root, "the pages' files (default: the installed web/)");
  app->add_option("--quit-after", o->quit_after, "stop after this many wall-clock seconds (0: run until Ctrl-C)");
  app->add_flag("--check", o->check, "only load and check the protocol and every file it names, then exit");
  add_motion_option(app, o->motion, "the practice and the task");
  cmd.app = app;
  cmd.run = [o]() {
    const char* me = "ersa lab: ";
    auto protocol = lab::load_protocol_file(o->protocol);
    if (!protocol) return std::cerr << me << protocol.error().message << "\n", kExitUsage;
    auto conf = study::load_run_configuration(protocol->scenario, {});
    if (!conf) return std::cerr << me << conf.error().message << "\n", kExitUsage;
    std::optional<op::Plan> plan;
    const std::string plan_path = protocol->plan.empty() ? op::plan_path_for_scenario(protocol->scenario) : protocol->plan;
    if (fs::exists(plan_path)) {
      auto p = op::load_plan_file(plan_path);
      if (!p) return std::cerr << me << p.error().message << "\n", kExitUsage;
      plan = *p;
    }
    auto tutorial = train::load_tutorial_file(protocol->tutorial_file.empty() ? ersa::data::path("scenarios/tutorial.yaml") : protocol->tutorial_file);
    if (!tutorial) return std::cerr << me << tutorial.error().message << "\n", kExitUsage;
    task::Scenario test = conf->scenario;
    const std::string schedule =
        protocol->schedule.empty() ? ersa::data::path("scenarios/schedules/mixed8_cross1_occupied.yaml") : protocol->schedule;
    if (auto r = study::apply_schedule_file(test, schedule); !r) return std::cerr << me << r.error().message << "\n", kExitUsage;
    if (o->check) {
      std::cout << me << o->protocol << ": ok (" << lab::phases_of(*protocol).size() << " phases, " << protocol->questionnaires.size()
                << " questionnaires)\n";
      return kExitOk;
    }
    if (o->participant < 1 || o->participant > 9999) return std::cerr << me << "--participant must be 1..9999\n", kExitUsage;
    if (o->port < 0 || o->port > 65535) return std::cerr << me << "--port must be 0..65535\n", kExitUsage;
    if (const std::string e = motion_rate_error(o->motion); !e.empty()) return std::cerr << me << e << "\n", kExitUsage;
    static const std::regex key_re("[A-Za-z0-9_-]{8,128}");
    for (const auto* k : {&o->participant_key, &o->researcher_key})
      if (!k->empty() && !std::regex_match(*k, key_re))
        return std::cerr << me << "a key is 8 to 128 letters, digits, _ or -\n", kExitUsage;
    if (o->participant_key.empty()) o->participant_key = new_key();
    if (o->researcher_key.empty()) o->researcher_key = new_key();
    if (o->participant_key == o->researcher_key) return std::cerr << me << "the two keys must differ\n", kExitUsage;
    const std::string web_root = o->web_root.empty() ? ersa::data::path("web") : o->web_root;
    if (!fs::exists(web_root + "/index.html") || !fs::exists(web_root + "/lab.js"))
      return std::cerr << me << web_root << "/index.html, lab.js: the page is missing\n", kExitUsage;

    char pname[16];
    std::snprintf(pname, sizeof pname, "p%04d", o->participant);
    const std::string pdir = o->out + "/participants/" + pname;
    std::error_code ec;
    fs::create_directories(pdir, ec);
    if (ec) return std::cerr << me << "cannot create " << pdir << ": " << ec.message() << "\n", kExitUsage;
    const task::Scenario used = plan ? op::teaching_scenario(conf->scenario, *plan) : conf->scenario;
    if (!write_file_atomic(o->out + "/protocol.yaml", config::read_text_file(o->protocol, "protocol"))) return kExitUsage;

    const study::CellRunConfig run_config = conf->cell_run_config();
    const auto perception_config = conf->system.perception;
    const auto system = conf->system;
    const std::uint64_t seed = o->seed;
    const std::optional<double> motion = o->motion;
    const op::Plan* plan_ptr = plan ? &*plan : nullptr;
    const train::Tutorial* tut = &*tutorial;
    auto factory = [&, used, test, schedule, run_config, perception_config, system, seed, motion](const std::string& out, bool practice) {
      fs::create_directories(out);
      if (!write_file_atomic(out + "/scenario.yaml", task::scenario_to_yaml(used))) throw std::runtime_error(out + ": cannot write");
      study::RunConfiguration resolved = *conf;
      resolved.scenario = used;
      if (auto saved = study::save_configuration(resolved, out); !saved) throw std::runtime_error(saved.error().message);
      train::TrainConfig cfg;
      cfg.seed = seed;
      cfg.out_dir = out;
      cfg.motion_rate_hz = motion.value_or(0.0);
      cfg.scenario_name = "scenario.yaml";
      cfg.settings = session_settings(system);
      auto s = std::make_unique<train::TrainSession>(used, cfg, plan_ptr, practice ? tut : nullptr);
      if (!practice)
        s->set_score_fn([test, schedule, run_config, perception_config](const Program& program, int hints, int undos) {
          auto run = study::run_in_cell(test, program, study::wrist_camera_perception_factory(test.random_seed, perception_config), run_config);
          if (!run) return nlohmann::json{{"error", run.error().message}};
          study::ResultMeta meta;
          meta.scenario_file = "../teach/scenario.yaml";
          meta.program_file = "../teach/program.json";
          meta.schedule = schedule;
          meta.seed = test.random_seed;
          meta.perception = "wrist_camera";
          const study::Rubric rubric = study::Rubric::default_rubric();
          study::RunReport r = study::run_report(*run, meta, rubric);
          study::PacuInput in;
          in.program = r.pacu.program;
          in.hints = hints;
          in.self_corrections = undos;
          r.pacu.level = study::pacu_level(rubric, in);
          r.pacu.hints = hints;
          r.pacu.self_corrections = undos;
          r.pacu.note = "hints: the researcher's answers in the console (or the simulated researcher's when no console was open)";
          return nlohmann::json(study::to_json(r));
        });
      return s;
    };
    lab::LabConfig lc;
    lc.participant = o->participant;
    lc.dir = pdir;
    lc.participant_key = o->participant_key;
    lc.researcher_key = o->researcher_key;
    lc.dt = used.physics.dt;
    std::unique_ptr<lab::LabSession> session;
    try {
      session = std::make_unique<lab::LabSession>(*protocol, lc, factory);
    } catch (const std::exception& e) {
      return std::cerr << me << e.what() << "\n", kExitUsage;
    }
    const std::string out = o->out;
    const int participant = o->participant;
    const std::uint64_t test_seed = test.random_seed;
    auto rows = [&, out, pdir, participant, seed, test_seed] {
      std::string error;
      if (auto row = lab_row(*protocol, pdir, participant, seed, test_seed, error)) {
        if (!error.empty()) std::cerr << me << error << "\n";
        if (!write_file_atomic(pdir + "/participant.json", batch::to_json(*row).dump(2) + "\n")) return;
      }
      write_participants_csv(*protocol, out);
    };
    session->set_on_change(rows);
    rows();

    train::ServerConfig sc;
    sc.bind = o->bind;
    sc.port = static_cast<unsigned short>(o->port);
    sc.web_root = web_root;
    const lab::LabSession* sp = session.get();
    sc.accept_ws = [sp](std::string_view target) { return sp->role_of(target) != lab::LabSession::Role::None; };
    train::Server server(sc, *session);
    unsigned short port = 0;
    try {
      port = server.listen();
    } catch (const std::exception& e) {
      return std::cerr << me << e.what() << "\n", kExitUsage;
    }
    const bool loopback = o->bind == "127.0.0.1" || o->bind == "::1";
    const std::string host = o->bind == "0.0.0.0" ? "127.0.0.1" : o->bind;
    std::cout << me << "participant " << participant << ": open http://" << host << ":" << port << "/?key=" << o->participant_key << "\n"
              << me << "researcher's console: open http://" << host << ":" << port << "/?key=" << o->researcher_key << "\n"
              << me << "listening on " << o->bind << ":" << port
              << (loopback ? " (this machine only; --bind 0.0.0.0 for participants on other machines)" : " (reachable from other machines)")
              << "\n"
              << me << "writing " << pdir << "/ ; at phase " << session->phase().id << "; Ctrl-C stops" << std::endl;
    std::signal(SIGINT, on_lab_signal);
    std::signal(SIGTERM, on_lab_signal);
    std::atomic<bool> stop{false};
    const auto t0 = std::chrono::steady_clock::now();
    const double quit_after = o->quit_after;
    std::thread watch([&] {
      while (!stop) {
        if (g_lab_stop || (quit_after > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > quit_after))
          stop = true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
    server.run(stop, [me](const std::string& line) { std::cout << me << line << std::endl; });
    watch.join();
    session->finish();
    rows();
    std::cout << me << "stopped at phase " << session->phase().id << (session->finished() ? " (the session is over)" : "") << " -> " << pdir
              << std::endl;
    return kExitOk;
  };
}

ERSA_REGISTER_COMMAND(67, add_lab);

}  // namespace ersa::cli
