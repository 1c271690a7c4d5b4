#include "study/store.h"

#include <fcntl.h>
#include <sqlite3.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <utility>

#include "study/error.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;

// The schema of formats.md section 14 at user_version 1. The three documented tables keep every
// documented column, in the documented order; version 1 declares their keys, makes the columns
// every row has NOT NULL, checks the documented value sets and adds responses.attention_passed.
// The stimuli table holds the manifest entries the trials refer to; the simulation tables are
// filled only by `gesturelab study simulate`. The value sets are written as OR chains: SQLite
// evaluates a CHECK's IN list through a temporary b-tree per row, four times slower to insert.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE participants(
  id TEXT PRIMARY KEY,
  external_id TEXT,
  seed INTEGER,
  created_at TEXT NOT NULL,
  completed_at TEXT);

CREATE TABLE trials(
  participant_id TEXT NOT NULL REFERENCES participants(id),
  idx INTEGER NOT NULL CHECK(idx >= 0),
  kind TEXT NOT NULL CHECK(kind = 'practice' OR kind = 'forced_choice' OR kind = 'ranking' OR kind = 'attention'),
  stimulus_ids TEXT NOT NULL CHECK(json_valid(stimulus_ids)),
  correct_dimension TEXT CHECK(correct_dimension = 'oac' OR correct_dimension = 'spc' OR correct_dimension = 'tmp' OR correct_dimension = 'flt' OR correct_dimension = 'pwr' OR correct_dimension = 'rep'),
  correct_direction TEXT CHECK(correct_direction = 'increase' OR correct_direction = 'decrease'),
  intent TEXT CHECK(intent = 'abrupt' OR intent = 'vigorous' OR intent = 'sluggish'),
  PRIMARY KEY(participant_id, idx));

CREATE TABLE responses(
  participant_id TEXT NOT NULL,
  trial_idx INTEGER NOT NULL,
  answered_at TEXT NOT NULL,
  rt_ms INTEGER CHECK(rt_ms >= 0),
  dimension TEXT CHECK(dimension = 'oac' OR dimension = 'spc' OR dimension = 'tmp' OR dimension = 'flt' OR dimension = 'pwr' OR dimension = 'rep'),
  direction TEXT CHECK(direction = 'increase' OR direction = 'decrease'),
  ranking TEXT CHECK(ranking IS NULL OR json_valid(ranking)),
  plays INTEGER CHECK(plays >= 0),
  attention_passed INTEGER CHECK(attention_passed = 0 OR attention_passed = 1),
  PRIMARY KEY(participant_id, trial_idx),
  FOREIGN KEY(participant_id, trial_idx) REFERENCES trials(participant_id, idx));

CREATE TABLE stimuli(
  id TEXT PRIMARY KEY,
  kind TEXT NOT NULL CHECK(kind = 'clip' OR kind = 'composite'),
  utterance TEXT,
  role TEXT CHECK(role = 'neutral' OR role = 'modified' OR role = 'strong' OR role = 'slight' OR role = 'inconsistent'),
  dimension TEXT CHECK(dimension = 'oac' OR dimension = 'spc' OR dimension = 'tmp' OR dimension = 'flt' OR dimension = 'pwr' OR dimension = 'rep'),
  direction TEXT CHECK(direction = 'increase' OR direction = 'decrease'),
  intent TEXT CHECK(intent = 'abrupt' OR intent = 'vigorous' OR intent = 'sluggish'),
  members TEXT CHECK(members IS NULL OR json_valid(members)));

CREATE TABLE simulation_info(
  key TEXT PRIMARY KEY,
  value TEXT NOT NULL);

CREATE TABLE simulation_expectations(
  dimension TEXT PRIMARY KEY CHECK(dimension = 'oac' OR dimension = 'spc' OR dimension = 'tmp' OR dimension = 'flt' OR dimension = 'pwr' OR dimension = 'rep' OR dimension = 'all'),
  expected_rate REAL NOT NULL CHECK(expected_rate BETWEEN 0 AND 1),
  expected_direction_rate REAL NOT NULL CHECK(expected_direction_rate BETWEEN 0 AND 1));

CREATE TABLE simulation_ranking(
  intent TEXT NOT NULL CHECK(intent = 'abrupt' OR intent = 'vigorous' OR intent = 'sluggish'),
  role TEXT NOT NULL CHECK(role = 'neutral' OR role = 'strong' OR role = 'slight' OR role = 'inconsistent'),
  worth REAL NOT NULL CHECK(worth > 0),
  expected_mean_rank REAL NOT NULL,
  expected_first_share REAL NOT NULL,
  PRIMARY KEY(intent, role));
)sql";

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

std::string json(const std::vector<std::string>& v) { return nlohmann::json(v).dump(); }

}  // namespace

struct Store::Impl {
  std::string path;
  Db db;
  Stmt participant, trial, response, completed, stimulus, expectation, ranking_expectation, info;
  bool in_transaction = false;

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

  Stmt prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v3(db.get(), sql, -1, SQLITE_PREPARE_PERSISTENT, &s, nullptr) != SQLITE_OK)
      fail(std::string("cannot prepare '") + sql + "'");
    return Stmt(s);
  }

  int userVersion() {
    Stmt s = prepare("PRAGMA user_version");
    if (sqlite3_step(s.get()) != SQLITE_ROW) fail("cannot read PRAGMA user_version");
    return sqlite3_column_int(s.get(), 0);
  }

  void configure() {
    sqlite3_extended_result_codes(db.get(), 1);
    sqlite3_busy_timeout(db.get(), kBusyTimeoutMs);
    exec("PRAGMA journal_mode=WAL");
    exec("PRAGMA synchronous=FULL");
    exec("PRAGMA foreign_keys=ON");
  }

  void prepareAll() {
    participant = prepare(
        "INSERT INTO participants(id, external_id, seed, created_at, completed_at) "
        "VALUES(?1, ?2, ?3, ?4, ?5)");
    trial = prepare(
        "INSERT INTO trials(participant_id, idx, kind, stimulus_ids, correct_dimension, "
        "correct_direction, intent) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7)");
    response = prepare(
        "INSERT INTO responses(participant_id, trial_idx, answered_at, rt_ms, dimension, "
        "direction, ranking, plays, attention_passed) VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9) "
        "ON CONFLICT(participant_id, trial_idx) DO NOTHING");
    completed = prepare("UPDATE participants SET completed_at = ?2 WHERE id = ?1");
    stimulus = prepare(
        "INSERT INTO stimuli(id, kind, utterance, role, dimension, direction, intent, members) "
        "VALUES(?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
    expectation = prepare(
        "INSERT INTO simulation_expectations(dimension, expected_rate, expected_direction_rate) "
        "VALUES(?1, ?2, ?3)");
    ranking_expectation = prepare(
        "INSERT INTO simulation_ranking(intent, role, worth, expected_mean_rank, "
        "expected_first_share) VALUES(?1, ?2, ?3, ?4, ?5)");
    info = prepare("INSERT OR REPLACE INTO simulation_info(key, value) VALUES(?1, ?2)");
  }

  // Binding helpers: index is 1-based, as in SQLite.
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

  // Steps a bound insert or update to completion and resets it; returns the rows changed.
  int run(Stmt& s, const std::string& row) {
    const int rc = sqlite3_step(s.get());
    const int changed = sqlite3_changes(db.get());
    if (rc != SQLITE_DONE) {
      const std::string msg = sqlite3_errmsg(db.get());
      sqlite3_reset(s.get());
      sqlite3_clear_bindings(s.get());
      throw StudyError(path, "cannot write " + row + ": " + msg);
    }
    sqlite3_reset(s.get());
    sqlite3_clear_bindings(s.get());
    return changed;
  }
};

Store::Store(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Store::Store(Store&&) noexcept = default;
Store& Store::operator=(Store&&) noexcept = default;
Store::~Store() = default;

const std::string& Store::path() const { return impl_->path; }

Store Store::create(const std::string& path) {
  if (path.empty()) throw StudyError("--db", "no database path given");
  // O_EXCL: the file is ours, and an existing one is never touched.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    if (errno == EEXIST)
      throw StudyError(path, "exists already; refusing to overwrite a study database");
    throw StudyError(path, std::string("cannot create: ") + std::strerror(errno));
  }
  ::close(fd);
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  try {
    sqlite3* db = nullptr;
    const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
    impl->db.reset(db);
    if (rc != SQLITE_OK) impl->fail("cannot open");
    impl->configure();
    impl->exec("BEGIN IMMEDIATE");
    impl->exec(kSchemaSql);
    impl->exec(("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
    impl->exec("COMMIT");
    impl->prepareAll();
  } catch (...) {
    impl.reset();
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix, ec);
    throw;
  }
  return Store(std::move(impl));
}

Store Store::open(const std::string& path) {
  if (!fs::is_regular_file(path)) throw StudyError(path, "no such study database");
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  impl->db.reset(db);
  if (rc != SQLITE_OK) impl->fail("cannot open");
  const int version = impl->userVersion();
  if (version != kSchemaVersion)
    throw StudyError(path, "schema version " + std::to_string(version) +
                               ", this gesturelab writes " + std::to_string(kSchemaVersion));
  impl->configure();
  impl->prepareAll();
  return Store(std::move(impl));
}

void Store::addParticipant(const ParticipantRow& r) {
  sqlite3_stmt* s = impl_->participant.get();
  impl_->bind(s, 1, r.id);
  impl_->bind(s, 2, r.external_id);
  impl_->bind(s, 3, r.seed);
  impl_->bind(s, 4, r.created_at);
  impl_->bind(s, 5, r.completed_at);
  impl_->run(impl_->participant, "participants (id='" + r.id + "')");
}

void Store::addTrial(const TrialRow& r) {
  sqlite3_stmt* s = impl_->trial.get();
  impl_->bind(s, 1, r.participant_id);
  impl_->bind(s, 2, r.idx);
  impl_->bind(s, 3, r.kind);
  impl_->bind(s, 4, json(r.stimulus_ids));
  impl_->bind(s, 5, r.correct_dimension);
  impl_->bind(s, 6, r.correct_direction);
  impl_->bind(s, 7, r.intent);
  impl_->run(impl_->trial, "trials (participant_id='" + r.participant_id +
                               "', idx=" + std::to_string(r.idx) + ")");
}

Store::Insert Store::addResponse(const ResponseRow& r) {
  sqlite3_stmt* s = impl_->response.get();
  impl_->bind(s, 1, r.participant_id);
  impl_->bind(s, 2, r.trial_idx);
  impl_->bind(s, 3, r.answered_at);
  impl_->bind(s, 4, r.rt_ms);
  impl_->bind(s, 5, r.dimension);
  impl_->bind(s, 6, r.direction);
  if (r.ranking) {
    impl_->bind(s, 7, json(*r.ranking));
  } else {
    sqlite3_bind_null(s, 7);
  }
  impl_->bind(s, 8, r.plays);
  if (r.attention_passed) {
    impl_->bind(s, 9, std::int64_t{*r.attention_passed ? 1 : 0});
  } else {
    sqlite3_bind_null(s, 9);
  }
  const int changed =
      impl_->run(impl_->response, "responses (participant_id='" + r.participant_id +
                                      "', trial_idx=" + std::to_string(r.trial_idx) + ")");
  return changed == 0 ? Insert::kDuplicate : Insert::kInserted;
}

void Store::setCompleted(const std::string& participant_id, const std::string& completed_at) {
  sqlite3_stmt* s = impl_->completed.get();
  impl_->bind(s, 1, participant_id);
  impl_->bind(s, 2, completed_at);
  if (impl_->run(impl_->completed, "participants (id='" + participant_id + "')") == 0)
    throw StudyError(impl_->path, "no participant '" + participant_id + "'");
}

void Store::addStimulus(const StimulusRow& r) {
  sqlite3_stmt* s = impl_->stimulus.get();
  impl_->bind(s, 1, r.id);
  impl_->bind(s, 2, r.kind);
  impl_->bind(s, 3, r.utterance);
  impl_->bind(s, 4, r.role);
  impl_->bind(s, 5, r.dimension);
  impl_->bind(s, 6, r.direction);
  impl_->bind(s, 7, r.intent);
  if (r.members.empty()) {
    sqlite3_bind_null(s, 8);
  } else {
    impl_->bind(s, 8, json(r.members));
  }
  impl_->run(impl_->stimulus, "stimuli (id='" + r.id + "')");
}

void Store::addExpectation(const ExpectationRow& r) {
  sqlite3_stmt* s = impl_->expectation.get();
  impl_->bind(s, 1, r.dimension);
  impl_->bind(s, 2, r.expected_rate);
  impl_->bind(s, 3, r.expected_direction_rate);
  impl_->run(impl_->expectation, "simulation_expectations (dimension='" + r.dimension + "')");
}

void Store::addRankingExpectation(const RankingExpectationRow& r) {
  sqlite3_stmt* s = impl_->ranking_expectation.get();
  impl_->bind(s, 1, r.intent);
  impl_->bind(s, 2, r.role);
  impl_->bind(s, 3, r.worth);
  impl_->bind(s, 4, r.expected_mean_rank);
  impl_->bind(s, 5, r.expected_first_share);
  impl_->run(impl_->ranking_expectation,
             "simulation_ranking (intent='" + r.intent + "', role='" + r.role + "')");
}

void Store::setSimulationInfo(const std::string& key, const std::string& value) {
  sqlite3_stmt* s = impl_->info.get();
  impl_->bind(s, 1, key);
  impl_->bind(s, 2, value);
  impl_->run(impl_->info, "simulation_info (key='" + key + "')");
}

void Store::transaction(const std::function<void()>& fn) {
  if (impl_->in_transaction) throw StudyError(impl_->path, "transaction() is not nestable");
  impl_->exec("BEGIN IMMEDIATE");
  impl_->in_transaction = true;
  try {
    fn();
  } catch (...) {
    impl_->in_transaction = false;
    sqlite3_exec(impl_->db.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  impl_->in_transaction = false;
  impl_->exec("COMMIT");
}

void createComplete(const std::string& path, const std::function<void(Store&)>& fill) {
  if (path.empty()) throw StudyError("--db", "no database path given");
  std::error_code ec;
  if (fs::exists(fs::symlink_status(path, ec)))
    throw StudyError(path, "exists already; refusing to overwrite a study database");
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir))
    throw StudyError(path, "directory '" + dir.string() + "' does not exist");
  // A hidden temporary beside the target (same file system, so the rename is atomic).
  std::string temp;
  for (int attempt = 0; attempt < 100 && temp.empty(); ++attempt) {
    const fs::path candidate = dir / ("." + target.filename().string() + ".tmp-" +
                                      std::to_string(::getpid()) + "-" + std::to_string(attempt));
    if (!fs::exists(candidate, ec)) temp = candidate.string();
  }
  if (temp.empty()) throw StudyError(path, "cannot find a free temporary name");
  const auto cleanup = [&temp] {
    std::error_code e;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(temp + suffix, e);
  };
  try {
    {
      Store store = Store::create(temp);
      fill(store);
    }  // closed: the last connection checkpoints the WAL and removes -wal and -shm
    if (::renameat2(AT_FDCWD, temp.c_str(), AT_FDCWD, path.c_str(), RENAME_NOREPLACE) != 0) {
      const int err = errno;
      throw StudyError(path, err == EEXIST
                                 ? std::string("exists already; refusing to overwrite a study "
                                               "database")
                                 : std::string("cannot rename the finished database into place: ") +
                                       std::strerror(err));
    }
    // The rename is durable once the directory is synced.
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
      ::fsync(dfd);
      ::close(dfd);
    }
  } catch (...) {
    cleanup();
    throw;
  }
}

}  // namespace gesturelab::study
