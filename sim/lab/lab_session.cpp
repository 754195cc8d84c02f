#include "lab/lab_session.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "ersa/json_fields.hpp"
#include "train/train_session.hpp"

namespace ersa::lab {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

void write_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::trunc);
    f << text;
    f.flush();
    if (!f) throw std::runtime_error(tmp + ": cannot write");
  }
  fs::rename(tmp, path);
}

std::string query_key(std::string_view target) {
  const auto q = target.find('?');
  if (q == std::string_view::npos) return {};
  std::string_view rest = target.substr(q + 1);
  while (!rest.empty()) {
    const auto amp = rest.find('&');
    const std::string_view kv = rest.substr(0, amp);
    if (kv.substr(0, 4) == "key=") return std::string(kv.substr(4));
    if (amp == std::string_view::npos) break;
    rest = rest.substr(amp + 1);
  }
  return {};
}

bool is_training(PhaseKind k) { return k == PhaseKind::Tutorial || k == PhaseKind::Practice || k == PhaseKind::Task; }

json questionnaire_view(const Questionnaire& q) {
  json items = json::array();
  for (const auto& it : q.items)
    items.push_back({{"id", it.id}, {"text", it.text}, {"low", it.low.empty() ? q.scale.low : it.low}, {"high", it.high.empty() ? q.scale.high : it.high}});
  return {{"id", q.id},
          {"title", q.title},
          {"instructions", q.instructions},
          {"scale", {{"min", q.scale.min}, {"max", q.scale.max}, {"step", q.scale.step}, {"low", q.scale.low}, {"high", q.scale.high}}},
          {"items", items}};
}

json answers_json(const Answers& a) {
  json j = json::object();
  for (const auto& [k, v] : a) j[k] = v ? json(*v) : json(nullptr);
  return j;
}

}  // namespace

LabSession::LabSession(const LabProtocol& protocol, LabConfig config, TrainFactory factory)
    : protocol_(protocol), cfg_(std::move(config)), factory_(std::move(factory)), phases_(phases_of(protocol_)) {
  fs::create_directories(cfg_.dir);
  const std::string lab_json = cfg_.dir + "/lab.json";
  int resume = 0;
  if (fs::exists(lab_json)) {
    std::ifstream f(lab_json);
    record_ = json::parse(f, nullptr, false);
    if (record_.is_discarded() || !record_.is_object() || record_.value("participant", 0) != cfg_.participant)
      throw std::runtime_error(lab_json + ": not this participant's lab.json (move it away to start again)");
    const std::string id = record_.value("phase", std::string());
    resume = -1;
    for (std::size_t i = 0; i < phases_.size(); ++i)
      if (phases_[i].id == id) resume = static_cast<int>(i);
    if (resume < 0) throw std::runtime_error(lab_json + ": phase '" + id + "' is not in this protocol (" + protocol_.file + ")");
    for (const auto& q : protocol_.questionnaires) {
      const json a = record_["answers"].value(q.id, json::object());
      for (const auto& [item, v] : a.items()) answers_[q.id][item] = v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt;
    }
    hint_requests_ = record_.value("hint_requests", 0);
  } else {
    record_ = {{"version", 1},          {"participant", cfg_.participant}, {"protocol", protocol_.file}, {"title", protocol_.title},
               {"phase", "consent"},    {"phases", json::array()},       {"answers", json::object()},  {"submitted", json::array()},
               {"notes", json::array()}, {"hints", json::array()},       {"outcome", ""},              {"consent", nullptr}};
  }
  events_.open(cfg_.dir + "/lab_events.jsonl", std::ios::app);
  if (!events_) throw std::runtime_error(cfg_.dir + "/lab_events.jsonl: cannot open");
  if (fs::exists(lab_json)) {
    event("resumed", {{"phase", phases_[resume].id}});
    log_.push_back("resuming participant " + std::to_string(cfg_.participant) + " at phase " + phases_[resume].id);
    // A practice or task the server was killed in starts again; what it wrote is kept.
    if (is_training(phases_[resume].kind)) {
      const std::string sub = phases_[resume].kind == PhaseKind::Task ? "teach" : "practice";
      if (fs::exists(cfg_.dir + "/" + sub)) {
        int n = 1;
        while (fs::exists(cfg_.dir + "/interrupted-" + std::to_string(n))) ++n;
        const std::string to = cfg_.dir + "/interrupted-" + std::to_string(n);
        fs::create_directories(to);
        fs::rename(cfg_.dir + "/" + sub, to + "/" + sub);
        event("interrupted", {{"phase", phases_[resume].id}, {"kept_in", "interrupted-" + std::to_string(n) + "/" + sub}});
      }
    }
  }
  phase_ = resume;
  enter(resume);
}

LabSession::~LabSession() = default;

std::string LabSession::utc_now() const {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double LabSession::since_start() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

void LabSession::event(const std::string& kind, json data) {
  json line = {{"utc", utc_now()}, {"t", std::round(since_start() * 1000) / 1000}, {"phase", phases_[phase_].id}, {"event", kind}};
  for (auto& [k, v] : data.items()) line[k] = v;
  events_ << line.dump() << "\n";
  events_.flush();
}

void LabSession::save() {
  record_["phase"] = phases_[phase_].id;
  record_["hint_requests"] = hint_requests_;
  write_atomic(cfg_.dir + "/lab.json", record_.dump(2) + "\n");
}

std::map<std::string, std::optional<double>> LabSession::scores() const {
  std::map<std::string, std::optional<double>> out;
  for (const auto& q : protocol_.questionnaires) {
    const auto it = answers_.find(q.id);
    const json submitted = record_.value("submitted", json::array());
    const bool asked = it != answers_.end() || std::count(submitted.begin(), submitted.end(), json(q.id)) > 0;
    for (auto& [k, v] : score(q, it == answers_.end() ? Answers{} : it->second)) out[k] = asked ? v : std::nullopt;
  }
  return out;
}

void LabSession::save_answers() {
  json all = json::object();
  for (const auto& q : protocol_.questionnaires) {
    const auto it = answers_.find(q.id);
    if (it == answers_.end()) continue;
    json scores = json::object();
    for (const auto& [k, v] : score(q, it->second)) scores[k] = v ? json(*v) : json(nullptr);
    all[q.id] = {{"file", q.file}, {"answers", answers_json(it->second)}, {"scores", scores}};
    record_["answers"][q.id] = answers_json(it->second);
    // The answers in `ersa questionnaire score`'s form: a lab can score them again from the file.
    std::string csv = "participant";
    for (const auto& item : q.items) csv += "," + item.id;
    csv += "\n" + std::to_string(cfg_.participant);
    for (const auto& item : q.items) {
      const auto a = it->second.find(item.id);
      csv += "," + (a == it->second.end() ? std::string() : format_score(a->second));
    }
    write_atomic(cfg_.dir + "/" + q.id + "_answers.csv", csv + "\n");
  }
  write_atomic(cfg_.dir + "/questionnaires.json", all.dump(2) + "\n");
}

void LabSession::changed() {
  if (on_change_) on_change_();
}

template <class M>
void LabSession::send(int client, const M& m) {
  outbox_.push_back({client, train::page::to_text(m), false});
}

void LabSession::drop(int client, const std::string& why) {
  log_.push_back("client " + std::to_string(client) + ": dropped message: " + why);
  send(client, train::page::Dropped{why});
}

LabSession::Role LabSession::role_of(std::string_view target) const {
  const std::string key = query_key(target);
  if (key.empty()) return Role::None;
  if (key == cfg_.participant_key) return Role::Participant;
  if (key == cfg_.researcher_key) return Role::Researcher;
  return Role::None;
}

int LabSession::connect_as(std::string_view target) {
  const Role role = role_of(target);
  if (role == Role::None) return -1;
  const int id = next_client_++;
  Client c;
  c.role = role;
  clients_[id] = c;
  send_lab(id);
  if (train_) {
    clients_[id].train_id = role == Role::Participant ? train_->connect() : train_->connect_viewer();
    lab_of_train_[clients_[id].train_id] = id;
  }
  event("connected", {{"role", role == Role::Participant ? "participant" : "researcher"}});
  send_console();
  return id;
}

void LabSession::disconnect(int client) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  if (train_ && it->second.train_id >= 0) {
    train_->disconnect(it->second.train_id);
    lab_of_train_.erase(it->second.train_id);
  }
  event("disconnected", {{"role", it->second.role == Role::Participant ? "participant" : "researcher"}});
  clients_.erase(it);
  send_console();
}

bool LabSession::is_hand(int client) const {
  const auto it = clients_.find(client);
  return it != clients_.end() && train_ && it->second.train_id >= 0 && train_->is_hand(it->second.train_id);
}

void LabSession::send_lab(int client) {
  msg::Lab m;
  const Phase& p = phases_[phase_];
  m.role = clients_.at(client).role == Role::Participant ? "participant" : "researcher";
  m.participant = cfg_.participant;
  m.title = protocol_.title;
  m.agree = protocol_.agree;
  m.decline = protocol_.decline;
  m.outcome = record_.value("outcome", std::string());
  m.finished = finished();
  m.phase.index = phase_;
  m.phase.count = static_cast<int>(phases_.size());
  m.phase.kind = fields::enum_name(p.kind);
  m.phase.id = p.id;
  for (const auto& ph : phases_) m.phases.push_back(ph.id);
  auto page = [&](const std::string& t, const std::string& x) { m.phase.title = t, m.phase.text = x; };
  switch (p.kind) {
    case PhaseKind::Consent: page(protocol_.consent.title, protocol_.consent.text); break;
    case PhaseKind::Introduction: page(protocol_.introduction.title, protocol_.introduction.text); break;
    case PhaseKind::Tutorial: page(protocol_.tutorial->title, protocol_.tutorial->text); break;
    case PhaseKind::Practice:
      page(protocol_.practice->title, protocol_.practice->text);
      m.phase.time_limit_s = protocol_.practice->time_limit_s;
      break;
    case PhaseKind::Task:
      page(protocol_.task.title, protocol_.task.text);
      m.phase.time_limit_s = protocol_.task.time_limit_s;
      break;
    case PhaseKind::Questionnaire: {
      const Questionnaire& q = protocol_.questionnaires[p.questionnaire];
      page(q.title, q.instructions);
      m.questionnaire = questionnaire_view(q);
      if (const auto it = answers_.find(q.id); it != answers_.end()) m.answers = answers_json(it->second);
      break;
    }
    case PhaseKind::Thanks: page(protocol_.thanks.title, protocol_.thanks.text); break;
  }
  if (train_ && (p.kind == PhaseKind::Practice || p.kind == PhaseKind::Task)) m.phase.elapsed_s = train_->time();
  send(client, m);
}

void LabSession::send_console() {
  msg::Console m;
  m.open_requests = open_requests_;
  int hints = 0;
  for (const auto& h : record_["hints"])
    if (h.value("phase", std::string()) == "task") {
      ++hints;
      const std::string k = h.value("kind", std::string());
      m.hints_by_kind[k] = m.hints_by_kind.value(k, 0) + 1;
    }
  m.hints = hints;
  for (const auto& n : record_["notes"]) m.notes.push_back({n.value("t", 0.0), n.value("utc", ""), n.value("phase", ""), n.value("text", "")});
  for (const auto& [id, c] : clients_)
    if (c.role == Role::Participant) m.participant_connected = true;
  for (const auto& [id, c] : clients_)
    if (c.role == Role::Researcher) send(id, m);
}

void LabSession::start_training(bool practice, bool tutorial) {
  train_ = factory_(cfg_.dir + (practice ? "/practice" : "/teach"), practice);
  if (tutorial) train_->start_tutorial();  // before the pages connect: their hello shows it running
  train_practice_ = practice;
  train_log_seen_ = 0;
  if (hook_) train_->set_blocking_hook(hook_);
  lab_of_train_.clear();
  // The participant's page first: it takes the hand.
  for (int pass = 0; pass < 2; ++pass)
    for (auto& [id, c] : clients_) {
      if ((pass == 0) != (c.role == Role::Participant)) continue;
      c.train_id = c.role == Role::Participant ? train_->connect() : train_->connect_viewer();
      lab_of_train_[c.train_id] = id;
    }
}

void LabSession::leave_training(const std::string& outcome) {
  if (!train_) return;
  const bool task = !train_practice_;
  if (task) {
    // The task's score: the program on the test schedule, with the hints given (the level).
    json result = train_->score();
    const std::string run = cfg_.dir + "/run";
    fs::create_directories(run);
    if (!result.is_null()) write_atomic(run + "/result.json", result.dump(2) + "\n");
    record_["outcome"] = outcome;
    event("task_scored", {{"outcome", outcome}, {"score_error", result.is_object() && result.contains("error")}});
  }
  train_->finish();
  for (auto& o : train_->take_outbox()) outbox_.push_back(std::move(o));  // last words to everyone connected
  clock_ += train_->time();
  state_messages_before_ += train_->state_messages();
  for (const auto& L = train_->log(); train_log_seen_ < L.size(); ++train_log_seen_) log_.push_back(L[train_log_seen_]);
  train_.reset();
  for (auto& [id, c] : clients_) c.train_id = -1;
  lab_of_train_.clear();
}

void LabSession::enter(int index) {
  const auto now = std::chrono::steady_clock::now();
  if (!record_["phases"].empty() && record_["phases"].back().value("left_utc", "").empty()) {
    record_["phases"].back()["left_utc"] = utc_now();
    record_["phases"].back()["seconds"] = std::round(std::chrono::duration<double>(now - phase_start_).count() * 1000) / 1000;
  }
  const PhaseKind was = phases_[phase_].kind;
  const PhaseKind kind = phases_[index].kind;
  // The practice cell is kept from the tutorial into the practice; anything else ends a training session.
  const bool keep = train_ && train_practice_ && was == PhaseKind::Tutorial && kind == PhaseKind::Practice;
  if (train_ && !keep) leave_training(record_.value("outcome", std::string()).empty() ? "completed" : record_.value("outcome", std::string()));
  phase_ = index;
  phase_start_ = now;
  record_["phases"].push_back({{"id", phases_[index].id}, {"entered_utc", utc_now()}, {"left_utc", ""}});
  if ((kind == PhaseKind::Tutorial || kind == PhaseKind::Practice) && !train_) {
    start_training(true, kind == PhaseKind::Tutorial);
  } else if (kind == PhaseKind::Task && !train_) {
    start_training(false, false);
  }
  if (kind == PhaseKind::Thanks) {
    record_["phases"].back()["left_utc"] = record_["phases"].back()["entered_utc"];
    record_["phases"].back()["seconds"] = 0;
  }
  event("phase", {{"entered", phases_[index].id}});
  save();
  for (const auto& [id, c] : clients_) send_lab(id);
  send_console();
  changed();
}

void LabSession::receive(int client, std::string_view text) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  if (text.size() > cfg_.max_message_bytes) return drop(client, "oversized message (" + std::to_string(text.size()) + " bytes)");
  if (json_fields::json_depth_exceeded(text) != std::string_view::npos) return drop(client, "nested too deeply");
  const json m = json::parse(text, nullptr, false);
  if (m.is_discarded() || !m.is_object() || !m.contains("type") || !m["type"].is_string()) return drop(client, "not a message");
  const std::string type = m["type"].get<std::string>();
  const Role role = it->second.role;
  if (type == "lab") {
    if (role != Role::Participant) return drop(client, "lab: only the participant's page moves through the protocol");
    return handle_lab(client, m);
  }
  if (type == "console") {
    if (role != Role::Researcher) return drop(client, "console: only the researcher's console may send this");
    return handle_console(client, m);
  }
  if (type == "hint" && role == Role::Participant) return request_hint(client);
  if (type == "score") return drop(client, "score: in a study the task is scored when it ends");
  if (!train_ || it->second.train_id < 0) return drop(client, type + ": no training in the phase '" + phases_[phase_].id + "'");
  if (role == Role::Researcher && type != "ping") return drop(client, type + ": the console only watches the cell");
  train_->receive(it->second.train_id, text);
}

void LabSession::handle_lab(int client, const json& m) {
  const std::string action = m.value("action", std::string());
  const Phase& p = phases_[phase_];
  if (action == "consent") {
    if (p.kind != PhaseKind::Consent) return drop(client, "lab: consent outside the consent page");
    if (!m.contains("agree") || !m["agree"].is_boolean()) return drop(client, "lab: consent needs a boolean 'agree'");
    const bool agree = m["agree"].get<bool>();
    record_["consent"] = agree;
    event("consent", {{"agree", agree}});
    if (!agree) {
      record_["outcome"] = "declined";
      return enter(static_cast<int>(phases_.size()) - 1);
    }
    return enter(phase_ + 1);
  }
  if (action == "answer") {
    if (p.kind != PhaseKind::Questionnaire) return drop(client, "lab: an answer outside a questionnaire");
    const Questionnaire& q = protocol_.questionnaires[p.questionnaire];
    if (m.value("questionnaire", std::string()) != q.id) return drop(client, "lab: answer to another questionnaire than " + q.id);
    const std::string item = m.value("item", std::string());
    if (!q.item(item)) return drop(client, "lab: no item '" + item + "' in " + q.id);
    if (!m.contains("value") || !(m["value"].is_number() || m["value"].is_null())) return drop(client, "lab: 'value' must be a number or null");
    std::optional<double> v;
    if (m["value"].is_number()) {
      v = m["value"].get<double>();
      if (const std::string e = answer_error(q, item, *v); !e.empty()) return drop(client, "lab: " + e);
    }
    answers_[q.id][item] = v;
    event("answer", {{"questionnaire", q.id}, {"item", item}, {"value", v ? json(*v) : json(nullptr)}});
    save_answers();
    save();
    send(client, msg::Saved{q.id, item});
    changed();
    return;
  }
  if (action == "next") {
    if (p.kind == PhaseKind::Consent) return drop(client, "lab: the consent page needs an answer");
    if (p.kind == PhaseKind::Thanks) return drop(client, "lab: the session is over");
    if (p.kind == PhaseKind::Questionnaire) {
      const Questionnaire& q = protocol_.questionnaires[p.questionnaire];
      record_["submitted"].push_back(q.id);
      answers_[q.id];  // asked, even with nothing answered
      save_answers();
    }
    if (p.kind == PhaseKind::Task) record_["outcome"] = "completed";
    return enter(phase_ + 1);
  }
  drop(client, "lab: unknown action '" + action + "'");
}

void LabSession::request_hint(int client) {
  if (!train_) return drop(client, "hint: no training in the phase '" + phases_[phase_].id + "'");
  ++hint_requests_;
  bool console = false;
  for (const auto& [id, c] : clients_)
    if (c.role == Role::Researcher) console = true;
  const auto [kind, answer] = train_->suggested_hint();
  event("hint_request", {{"request", hint_requests_}, {"t", train_->time()}});
  if (!console) {
    // Nobody at the console: the simulated researcher answers, as in `ersa train`.
    train_->researcher_hint(kind, answer);
    record_["hints"].push_back({{"phase", phases_[phase_].id}, {"t", train_->time()}, {"kind", kind}, {"answer", answer}, {"by", "simulated"}});
    event("hint", {{"kind", kind}, {"by", "simulated"}});
  } else {
    ++open_requests_;
    for (const auto& [id, c] : clients_)
      if (c.role == Role::Researcher) send(id, msg::HintRequest{hint_requests_, train_->time(), kind, answer});
  }
  save();
  send_console();
}

void LabSession::handle_console(int client, const json& m) {
  const std::string action = m.value("action", std::string());
  if (action == "hint") {
    if (!train_) return drop(client, "console: no training in the phase '" + phases_[phase_].id + "' to give a hint in");
    std::string kind = "researcher", answer = m.value("text", std::string());
    if (m.value("suggested", false)) {
      std::tie(kind, answer) = train_->suggested_hint();
    } else if (answer.empty()) {
      return drop(client, "console: a hint needs 'text' (or 'suggested': true)");
    }
    train_->researcher_hint(kind, answer);
    if (open_requests_ > 0) --open_requests_;
    record_["hints"].push_back({{"phase", phases_[phase_].kind == PhaseKind::Task ? "task" : phases_[phase_].id},
                                {"t", train_->time()}, {"kind", kind}, {"answer", answer}, {"by", "researcher"}});
    event("hint", {{"kind", kind}, {"by", "researcher"}, {"answer", answer}});
    save();
    send_console();
    changed();
    return;
  }
  if (action == "note") {
    const std::string text = m.value("text", std::string());
    if (text.empty()) return drop(client, "console: a note needs 'text'");
    const json n = {{"t", std::round(since_start() * 1000) / 1000}, {"utc", utc_now()}, {"phase", phases_[phase_].id}, {"text", text}};
    record_["notes"].push_back(n);
    event("note", {{"text", text}});
    save();
    send_console();
    return;
  }
  if (action == "end_task" || action == "end") {
    if (finished()) return drop(client, "console: the session is over");
    const bool in_task = phases_[phase_].kind == PhaseKind::Task;
    if (action == "end_task" && !in_task) return drop(client, "console: not in the task");
    event("ended_by_researcher", {{"action", action}});
    if (in_task || record_.value("outcome", std::string()).empty()) record_["outcome"] = "ended_by_researcher";
    if (action == "end") return enter(static_cast<int>(phases_.size()) - 1);
    return enter(phase_ + 1);
  }
  drop(client, "console: unknown action '" + action + "'");
}

void LabSession::step() {
  if (!train_) {
    clock_ += cfg_.dt;
    return;
  }
  train_->step();
  const Phase& p = phases_[phase_];
  const double limit = p.kind == PhaseKind::Task ? protocol_.task.time_limit_s
                       : p.kind == PhaseKind::Practice ? protocol_.practice->time_limit_s : 0.0;
  if (limit > 0 && train_->time() >= limit) {
    event("time_limit", {{"t", train_->time()}});
    if (p.kind == PhaseKind::Task) record_["outcome"] = "time_limit";
    enter(phase_ + 1);
  }
}

double LabSession::time() const { return clock_ + (train_ ? train_->time() : 0.0); }

void LabSession::publish_due(bool behind) {
  if (train_) train_->publish_due(behind);
}

std::vector<train::Outgoing> LabSession::take_outbox() {
  if (train_) {
    for (auto& o : train_->take_outbox()) {
      if (o.client >= 0) {
        const auto it = lab_of_train_.find(o.client);
        if (it == lab_of_train_.end()) continue;
        o.client = it->second;
      } else if (!o.binary && o.data.rfind("{\"type\":\"state\"", 0) == 0) {
        // The cell's 100 Hz state: every one to the participant, one in console_state_every to the
        // console, which only watches (a page drawing every state takes a core that the
        // participant's hand needs on a small machine).
        const bool to_console = ++states_seen_ % cfg_.console_state_every == 0;
        for (const auto& [id, c] : clients_)
          if (c.train_id >= 0 && (c.role == Role::Participant || to_console)) outbox_.push_back({id, o.data, false});
        continue;
      }
      outbox_.push_back(std::move(o));
    }
    const auto& L = train_->log();
    for (; train_log_seen_ < L.size(); ++train_log_seen_) log_.push_back(L[train_log_seen_]);
  }
  std::vector<train::Outgoing> out;
  out.swap(outbox_);
  return out;
}

void LabSession::set_blocking_hook(std::function<void()> hook) {
  hook_ = std::move(hook);
  if (train_) train_->set_blocking_hook(hook_);
}

std::int64_t LabSession::state_messages() const { return state_messages_before_ + (train_ ? train_->state_messages() : 0); }

void LabSession::finish() {
  if (!train_) return;
  train_->finish();
  for (const auto& L = train_->log(); train_log_seen_ < L.size(); ++train_log_seen_) log_.push_back(L[train_log_seen_]);
  event("stopped", {{"t", train_->time()}});
}

}  // namespace ersa::lab
