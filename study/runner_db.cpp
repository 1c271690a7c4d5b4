#include "study/runner_db.h"

#include <sqlite3.h>

#include <nlohmann/json.hpp>
#include <utility>

#include "study/error.h"
#include "study/export.h"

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

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

std::optional<std::string> text(sqlite3_stmt* s, int col) {
  if (sqlite3_column_type(s, col) == SQLITE_NULL) return std::nullopt;
  return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s, col)),
                     static_cast<std::size_t>(sqlite3_column_bytes(s, col)));
}
std::string textOr(sqlite3_stmt* s, int col) { return text(s, col).value_or(""); }
std::optional<std::int64_t> integer(sqlite3_stmt* s, int col) {
  if (sqlite3_column_type(s, col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_int64(s, col);
}
std::optional<double> real(sqlite3_stmt* s, int col) {
  if (sqlite3_column_type(s, col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_double(s, col);
}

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
  std::string path;
  Db db;
  Stmt session, event, questionnaire, session_end;

  [[noreturn]] void fail(const std::string& what) const {
    throw StudyError(path, what + ": " + sqlite3_errmsg(db.get()));
  }
  void exec(const char* sql) {
    char* err = nullptr;
    if (sqlite3_exec(db.get(), sql, nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err != nullptr ? err : sqlite3_errmsg(db.get());
      sqlite3_free(err);
      throw StudyError(
          path, std::string("cannot run '") + std::string(sql).substr(0, 40) + "...': " + msg);
    }
  }
  Stmt prepare(const char* sql, unsigned flags = 0) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v3(db.get(), sql, -1, flags, &s, nullptr) != SQLITE_OK)
      fail(std::string("cannot prepare '") + sql + "'");
    return Stmt(s);
  }
  void bind(sqlite3_stmt* s, int i, const std::string& v) {
    sqlite3_bind_text(s, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void bind(sqlite3_stmt* s, int i, std::int64_t v) { sqlite3_bind_int64(s, i, v); }
  void bind(sqlite3_stmt* s, int i, double v) { sqlite3_bind_double(s, i, v); }
  template <class T>
  void bind(sqlite3_stmt* s, int i, const std::optional<T>& v) {
    if (v) {
      bind(s, i, *v);
    } else {
      sqlite3_bind_null(s, i);
    }
  }
  int run(Stmt& s, const std::string& row) {
    const int rc = sqlite3_step(s.get());
    const int changed = sqlite3_changes(db.get());
    const std::string msg = rc == SQLITE_DONE ? "" : sqlite3_errmsg(db.get());
    sqlite3_reset(s.get());
    sqlite3_clear_bindings(s.get());
    if (rc != SQLITE_DONE) throw StudyError(path, "cannot write " + row + ": " + msg);
    return changed;
  }
  // Steps a query, calling fn for each row.
  template <class Fn>
  void each(const char* sql, Fn fn) {
    Stmt s = prepare(sql);
    int rc;
    while ((rc = sqlite3_step(s.get())) == SQLITE_ROW) fn(s.get());
    if (rc != SQLITE_DONE) fail(std::string("cannot read '") + sql + "'");
  }
};

RunnerDb::RunnerDb(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RunnerDb::RunnerDb(RunnerDb&&) noexcept = default;
RunnerDb& RunnerDb::operator=(RunnerDb&&) noexcept = default;
RunnerDb::~RunnerDb() = default;

RunnerDb RunnerDb::open(const std::string& path) {
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  impl->db.reset(db);
  if (rc != SQLITE_OK) impl->fail("cannot open");
  sqlite3_extended_result_codes(db, 1);
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  impl->exec("PRAGMA journal_mode=WAL");
  impl->exec("PRAGMA synchronous=FULL");
  impl->exec("PRAGMA foreign_keys=ON");
  impl->exec(kRunnerSchemaSql);
  impl->session = impl->prepare(
      "INSERT INTO sessions(token_sha256, participant_id, list, prolific_pid, study_id, "
      "session_id, created_at) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)",
      SQLITE_PREPARE_PERSISTENT);
  impl->event = impl->prepare(
      "INSERT INTO playback_events(participant_id, trial_idx, position, stimulus_id, type, "
      "media_time, detail, received_at, received_ms) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)",
      SQLITE_PREPARE_PERSISTENT);
  impl->questionnaire = impl->prepare(
      "INSERT INTO questionnaire(participant_id, age_range, gender, agent_experience, "
      "answered_at) VALUES(?1, ?2, ?3, ?4, ?5) ON CONFLICT(participant_id) DO NOTHING",
      SQLITE_PREPARE_PERSISTENT);
  impl->session_end = impl->prepare(
      "INSERT INTO session_ends(participant_id, reason, ended_at) VALUES(?1, ?2, ?3) "
      "ON CONFLICT(participant_id) DO NOTHING",
      SQLITE_PREPARE_PERSISTENT);
  return RunnerDb(std::move(impl));
}

void RunnerDb::addSession(const SessionRow& r) {
  sqlite3_stmt* s = impl_->session.get();
  impl_->bind(s, 1, r.token_sha256);
  impl_->bind(s, 2, r.participant_id);
  impl_->bind(s, 3, r.list);
  impl_->bind(s, 4, r.prolific_pid);
  impl_->bind(s, 5, r.study_id);
  impl_->bind(s, 6, r.session_id);
  impl_->bind(s, 7, r.created_at);
  impl_->run(impl_->session, "sessions (participant_id='" + r.participant_id + "')");
}

void RunnerDb::addEvent(const EventRow& r) {
  sqlite3_stmt* s = impl_->event.get();
  impl_->bind(s, 1, r.participant_id);
  impl_->bind(s, 2, r.trial_idx);
  impl_->bind(s, 3, r.position);
  impl_->bind(s, 4, r.stimulus_id);
  impl_->bind(s, 5, r.type);
  impl_->bind(s, 6, r.media_time);
  impl_->bind(s, 7, r.detail);
  impl_->bind(s, 8, r.received_at);
  impl_->bind(s, 9, r.received_ms);
  impl_->run(impl_->event, "playback_events (participant_id='" + r.participant_id + "')");
}

bool RunnerDb::addQuestionnaire(const QuestionnaireRow& r) {
  sqlite3_stmt* s = impl_->questionnaire.get();
  impl_->bind(s, 1, r.participant_id);
  impl_->bind(s, 2, r.age_range);
  impl_->bind(s, 3, r.gender);
  impl_->bind(s, 4, r.agent_experience);
  impl_->bind(s, 5, r.answered_at);
  return impl_->run(impl_->questionnaire,
                    "questionnaire (participant_id='" + r.participant_id + "')") == 1;
}

void RunnerDb::transaction(const std::function<void()>& fn) {
  impl_->exec("BEGIN IMMEDIATE");
  try {
    fn();
  } catch (...) {
    sqlite3_exec(impl_->db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl_->exec("COMMIT");
}

std::vector<SessionRow> RunnerDb::sessions() {
  std::vector<SessionRow> out;
  impl_->each(
      "SELECT token_sha256, participant_id, list, prolific_pid, study_id, session_id, created_at "
      "FROM sessions ORDER BY rowid",
      [&](sqlite3_stmt* s) {
        out.push_back({textOr(s, 0), textOr(s, 1), sqlite3_column_int64(s, 2), text(s, 3),
                       text(s, 4), text(s, 5), textOr(s, 6)});
      });
  return out;
}

std::vector<ParticipantRow> RunnerDb::participants() {
  std::vector<ParticipantRow> out;
  impl_->each(
      "SELECT id, external_id, seed, created_at, completed_at FROM participants ORDER BY rowid",
      [&](sqlite3_stmt* s) {
        out.push_back({textOr(s, 0), text(s, 1), integer(s, 2), textOr(s, 3), text(s, 4)});
      });
  return out;
}

std::vector<TrialRow> RunnerDb::trials() {
  std::vector<TrialRow> out;
  impl_->each(
      "SELECT participant_id, idx, kind, stimulus_ids, correct_dimension, correct_direction, "
      "intent FROM trials ORDER BY participant_id, idx",
      [&](sqlite3_stmt* s) {
        TrialRow t;
        t.participant_id = textOr(s, 0);
        t.idx = sqlite3_column_int64(s, 1);
        t.kind = textOr(s, 2);
        t.stimulus_ids = stringArray(textOr(s, 3));
        t.correct_dimension = text(s, 4);
        t.correct_direction = text(s, 5);
        t.intent = text(s, 6);
        out.push_back(std::move(t));
      });
  return out;
}

std::vector<ResponseRow> RunnerDb::responses() {
  std::vector<ResponseRow> out;
  impl_->each(
      "SELECT participant_id, trial_idx, answered_at, rt_ms, dimension, direction, ranking, "
      "plays, attention_passed FROM responses ORDER BY participant_id, trial_idx",
      [&](sqlite3_stmt* s) {
        ResponseRow r;
        r.participant_id = textOr(s, 0);
        r.trial_idx = sqlite3_column_int64(s, 1);
        r.answered_at = textOr(s, 2);
        r.rt_ms = integer(s, 3);
        r.dimension = text(s, 4);
        r.direction = text(s, 5);
        if (const auto rk = text(s, 6)) r.ranking = stringArray(*rk);
        r.plays = integer(s, 7);
        if (const auto a = integer(s, 8)) r.attention_passed = *a != 0;
        out.push_back(std::move(r));
      });
  return out;
}

std::vector<EventRow> RunnerDb::events() {
  std::vector<EventRow> out;
  impl_->each(
      "SELECT participant_id, trial_idx, position, stimulus_id, type, media_time, detail, "
      "received_at, received_ms FROM playback_events ORDER BY id",
      [&](sqlite3_stmt* s) {
        out.push_back({textOr(s, 0), sqlite3_column_int64(s, 1), sqlite3_column_int64(s, 2),
                       textOr(s, 3), textOr(s, 4), real(s, 5), text(s, 6), textOr(s, 7),
                       sqlite3_column_int64(s, 8)});
      });
  return out;
}

std::set<std::string> RunnerDb::stimulusIds() {
  std::set<std::string> out;
  impl_->each("SELECT id FROM stimuli", [&](sqlite3_stmt* s) { out.insert(textOr(s, 0)); });
  return out;
}

std::set<std::string> RunnerDb::questionnaireParticipants() {
  std::set<std::string> out;
  impl_->each("SELECT participant_id FROM questionnaire",
              [&](sqlite3_stmt* s) { out.insert(textOr(s, 0)); });
  return out;
}

std::string RunnerDb::exportCsv() { return exportResponsesCsv(impl_->db.get(), impl_->path); }

void RunnerDb::addSessionEnd(const SessionEndRow& r) {
  sqlite3_stmt* s = impl_->session_end.get();
  impl_->bind(s, 1, r.participant_id);
  impl_->bind(s, 2, r.reason);
  impl_->bind(s, 3, r.ended_at);
  impl_->run(impl_->session_end, "session_ends (participant_id='" + r.participant_id + "')");
}

std::vector<SessionEndRow> RunnerDb::sessionEnds() {
  std::vector<SessionEndRow> out;
  impl_->each("SELECT participant_id, reason, ended_at FROM session_ends ORDER BY rowid",
              [&](sqlite3_stmt* s) {
                out.push_back({textOr(s, 0), textOr(s, 1), textOr(s, 2)});
              });
  return out;
}

std::optional<std::string> RunnerDb::info(const std::string& key) {
  Stmt s = impl_->prepare("SELECT value FROM runner_info WHERE key = ?1");
  impl_->bind(s.get(), 1, key);
  std::optional<std::string> out;
  const int rc = sqlite3_step(s.get());
  if (rc == SQLITE_ROW)
    out = text(s.get(), 0);
  else if (rc != SQLITE_DONE)
    impl_->fail("cannot read runner_info");
  return out;
}

void RunnerDb::setInfo(const std::string& key, const std::string& value) {
  Stmt s = impl_->prepare(
      "INSERT INTO runner_info(key, value) VALUES(?1, ?2) "
      "ON CONFLICT(key) DO UPDATE SET value = excluded.value");
  impl_->bind(s.get(), 1, key);
  impl_->bind(s.get(), 2, value);
  impl_->run(s, "runner_info (key='" + key + "')");
}

}  // namespace gesturelab::study
