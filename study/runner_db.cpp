#include "study/runner_db.h"

#include <nlohmann/json.hpp>
#include <utility>

#include "study/error.h"
#include "study/export.h"
#include "study/sqlite.h"

namespace gesturelab::study {
namespace {

// The runner's tables (docs/study-runner.md, "Database"). IF NOT EXISTS: a database the runner
// has served before keeps them; one that only study::Store created gets them.
constexpr const char* kRunnerSchemaSql = R"sql(
CREATE TABLE IF NOT EXISTS sessions(
  token_sha256 TEXT PRIMARY KEY CHECK(length(token_sha256) = 64),
  participant_id TEXT NOT NULL UNIQUE REFERENCES participants(id),
  list INTEGER NOT NULL CHECK(list >= 0),
  prolific_pid TEXT,
  study_id TEXT,
  session_id TEXT,
  created_at TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS playback_events(
  id INTEGER PRIMARY KEY,
  participant_id TEXT NOT NULL,
  trial_idx INTEGER NOT NULL,
  position INTEGER NOT NULL CHECK(position >= 0),
  stimulus_id TEXT NOT NULL,
  type TEXT NOT NULL CHECK(type IN ('play','pause','seek','ended','stall','error','no_play')),
  media_time REAL,
  detail TEXT,
  received_at TEXT NOT NULL,
  received_ms INTEGER NOT NULL,
  FOREIGN KEY(participant_id, trial_idx) REFERENCES trials(participant_id, idx));
CREATE INDEX IF NOT EXISTS playback_events_trial ON playback_events(participant_id, trial_idx);
CREATE TABLE IF NOT EXISTS questionnaire(
  participant_id TEXT PRIMARY KEY REFERENCES participants(id),
  age_range TEXT,
  gender TEXT,
  agent_experience TEXT,
  answered_at TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS runner_info(
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS session_ends(
  participant_id TEXT PRIMARY KEY REFERENCES participants(id),
  reason TEXT NOT NULL CHECK(reason IN ('attention_failed')),
  ended_at TEXT NOT NULL);
)sql";

std::vector<std::string> stringArray(const std::string& json_text) {
  std::vector<std::string> out;
  const nlohmann::json j = nlohmann::json::parse(json_text, nullptr, false);
  if (j.is_array())
    for (const auto& v : j)
      if (v.is_string()) out.push_back(v.get<std::string>());
  return out;
}

}  // namespace

struct RunnerDb::Impl {
  Db db;
  Statement session, event, questionnaire, session_end;
  explicit Impl(Db d) : db(std::move(d)) {}
};

RunnerDb::RunnerDb(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunnerDb::RunnerDb(RunnerDb&&) noexcept = default;
RunnerDb& RunnerDb::operator=(RunnerDb&&) noexcept = default;
RunnerDb::~RunnerDb() = default;

RunnerDb RunnerDb::open(const std::string& path) {
  auto impl = std::make_unique<Impl>(Db::open(path));
  impl->db.configure();
  impl->db.exec(kRunnerSchemaSql);
  impl->session = impl->db.prepare(
      "INSERT INTO sessions(token_sha256, participant_id, list, prolific_pid, study_id, "
      "session_id, created_at) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)",
      true);
  impl->event = impl->db.prepare(
      "INSERT INTO playback_events(participant_id, trial_idx, position, stimulus_id, type, "
      "media_time, detail, received_at, received_ms) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
      true);
  impl->questionnaire = impl->db.prepare(
      "INSERT INTO questionnaire(participant_id, age_range, gender, agent_experience, "
      "answered_at) VALUES(?1, ?2, ?3, ?4, ?5) ON CONFLICT(participant_id) DO NOTHING",
      true);
  impl->session_end = impl->db.prepare(
      "INSERT INTO session_ends(participant_id, reason, ended_at) VALUES(?1, ?2, ?3) "
      "ON CONFLICT(participant_id) DO NOTHING",
      true);
  return RunnerDb(std::move(impl));
}

void RunnerDb::addSession(const SessionRow& r) {
  impl_->db.write(impl_->session, "sessions (participant_id='" + r.participant_id + "')",
                  r.token_sha256, r.participant_id, r.list, r.prolific_pid, r.study_id,
                  r.session_id, r.created_at);
}

void RunnerDb::addEvent(const EventRow& r) {
  impl_->db.write(impl_->event, "playback_events (participant_id='" + r.participant_id + "')",
                  r.participant_id, r.trial_idx, r.position, r.stimulus_id, r.type, r.media_time,
                  r.detail, r.received_at, r.received_ms);
}

bool RunnerDb::addQuestionnaire(const QuestionnaireRow& r) {
  return impl_->db.write(
             impl_->questionnaire, "questionnaire (participant_id='" + r.participant_id + "')",
             r.participant_id, r.age_range, r.gender, r.agent_experience, r.answered_at) == 1;
}

void RunnerDb::transaction(const std::function<void()>& fn) { impl_->db.transaction(fn); }

std::vector<SessionRow> RunnerDb::sessions() {
  std::vector<SessionRow> out;
  impl_->db.each(
      "SELECT token_sha256, participant_id, list, prolific_pid, study_id, session_id, created_at "
      "FROM sessions ORDER BY rowid",
      [&](const Statement& s) {
        out.push_back(
            {s.textOr(0), s.textOr(1), s.int64(2), s.text(3), s.text(4), s.text(5), s.textOr(6)});
      });
  return out;
}

std::vector<ParticipantRow> RunnerDb::participants() {
  std::vector<ParticipantRow> out;
  impl_->db.each(
      "SELECT id, external_id, seed, created_at, completed_at FROM participants ORDER BY rowid",
      [&](const Statement& s) {
        out.push_back({s.textOr(0), s.text(1), s.integer(2), s.textOr(3), s.text(4)});
      });
  return out;
}

std::vector<TrialRow> RunnerDb::trials() {
  std::vector<TrialRow> out;
  impl_->db.each(
      "SELECT participant_id, idx, kind, stimulus_ids, correct_dimension, correct_direction, "
      "intent FROM trials ORDER BY participant_id, idx",
      [&](const Statement& s) {
        TrialRow t;
        t.participant_id = s.textOr(0);
        t.idx = s.int64(1);
        t.kind = s.textOr(2);
        t.stimulus_ids = stringArray(s.textOr(3));
        t.correct_dimension = s.text(4);
        t.correct_direction = s.text(5);
        t.intent = s.text(6);
        out.push_back(std::move(t));
      });
  return out;
}

std::vector<ResponseRow> RunnerDb::responses() {
  std::vector<ResponseRow> out;
  impl_->db.each(
      "SELECT participant_id, trial_idx, answered_at, rt_ms, dimension, direction, ranking, "
      "plays, attention_passed FROM responses ORDER BY participant_id, trial_idx",
      [&](const Statement& s) {
        ResponseRow r;
        r.participant_id = s.textOr(0);
        r.trial_idx = s.int64(1);
        r.answered_at = s.textOr(2);
        r.rt_ms = s.integer(3);
        r.dimension = s.text(4);
        r.direction = s.text(5);
        if (const auto rk = s.text(6)) r.ranking = stringArray(*rk);
        r.plays = s.integer(7);
        if (const auto a = s.integer(8)) r.attention_passed = *a != 0;
        out.push_back(std::move(r));
      });
  return out;
}

std::vector<EventRow> RunnerDb::events() {
  std::vector<EventRow> out;
  impl_->db.each(
      "SELECT participant_id, trial_idx, position, stimulus_id, type, media_time, detail, "
      "received_at, received_ms FROM playback_events ORDER BY id",
      [&](const Statement& s) {
        out.push_back({s.textOr(0), s.int64(1), s.int64(2), s.textOr(3), s.textOr(4), s.real(5),
                       s.text(6), s.textOr(7), s.int64(8)});
      });
  return out;
}

std::set<std::string> RunnerDb::stimulusIds() {
  std::set<std::string> out;
  impl_->db.each("SELECT id FROM stimuli", [&](const Statement& s) { out.insert(s.textOr(0)); });
  return out;
}

std::set<std::string> RunnerDb::questionnaireParticipants() {
  std::set<std::string> out;
  impl_->db.each("SELECT participant_id FROM questionnaire",
                 [&](const Statement& s) { out.insert(s.textOr(0)); });
  return out;
}

std::string RunnerDb::exportCsv() { return exportResponsesCsv(impl_->db.get(), impl_->db.path()); }

void RunnerDb::addSessionEnd(const SessionEndRow& r) {
  impl_->db.write(impl_->session_end, "session_ends (participant_id='" + r.participant_id + "')",
                  r.participant_id, r.reason, r.ended_at);
}

std::vector<SessionEndRow> RunnerDb::sessionEnds() {
  std::vector<SessionEndRow> out;
  impl_->db.each("SELECT participant_id, reason, ended_at FROM session_ends ORDER BY rowid",
                 [&](const Statement& s) {
                   out.push_back({s.textOr(0), s.textOr(1), s.textOr(2)});
                 });
  return out;
}

std::optional<std::string> RunnerDb::info(const std::string& key) {
  Statement s = impl_->db.prepare("SELECT value FROM runner_info WHERE key = ?1");
  s.bind(1, key);
  switch (s.step()) {
    case Statement::Step::kRow:
      return s.text(0);
    case Statement::Step::kDone:
      return std::nullopt;
    case Statement::Step::kError:
      break;
  }
  impl_->db.fail("cannot read runner_info");
}

void RunnerDb::setInfo(const std::string& key, const std::string& value) {
  Statement s = impl_->db.prepare(
      "INSERT INTO runner_info(key, value) VALUES(?1, ?2) "
      "ON CONFLICT(key) DO UPDATE SET value = excluded.value");
  impl_->db.write(s, "runner_info (key='" + key + "')", key, value);
}

}  // namespace gesturelab::study
