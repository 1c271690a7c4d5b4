#include "study/sqlite.h"

#include <sqlite3.h>

#include <utility>

#include "base/file_io.h"
#include "base/sqlite_file.h"
#include "study/error.h"
#include "study/store.h"

namespace gesturelab::study {

void Statement::Finalize::operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }

Statement::Statement(sqlite3_stmt* s) : s_(s) {}

void Statement::bind(int i, const std::string& v) {
  sqlite3_bind_text(s_.get(), i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
}
void Statement::bind(int i, std::int64_t v) { sqlite3_bind_int64(s_.get(), i, v); }
void Statement::bind(int i, double v) { sqlite3_bind_double(s_.get(), i, v); }
void Statement::bindNull(int i) { sqlite3_bind_null(s_.get(), i); }

Statement::Step Statement::step() {
  switch (sqlite3_step(s_.get())) {
    case SQLITE_ROW:
      return Step::kRow;
    case SQLITE_DONE:
      return Step::kDone;
    default:
      return Step::kError;
  }
}

std::optional<std::string> Statement::text(int col) const {
  if (sqlite3_column_type(s_.get(), col) == SQLITE_NULL) return std::nullopt;
  return std::string(reinterpret_cast<const char*>(sqlite3_column_text(s_.get(), col)),
                     static_cast<std::size_t>(sqlite3_column_bytes(s_.get(), col)));
}
std::string Statement::textOr(int col) const { return text(col).value_or(""); }
std::optional<std::int64_t> Statement::integer(int col) const {
  if (sqlite3_column_type(s_.get(), col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_int64(s_.get(), col);
}
std::int64_t Statement::int64(int col) const { return sqlite3_column_int64(s_.get(), col); }
std::optional<double> Statement::real(int col) const {
  if (sqlite3_column_type(s_.get(), col) == SQLITE_NULL) return std::nullopt;
  return sqlite3_column_double(s_.get(), col);
}

void Db::Close::operator()(sqlite3* db) const { sqlite3_close_v2(db); }

Db Db::open(const std::string& path) {
  Db d;
  d.path_ = path;
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  d.db_.reset(db);  // also on failure: SQLite allocates the handle that carries the message
  if (rc != SQLITE_OK) d.fail("cannot open");
  return d;
}

Db Db::openReadOnly(const std::string& path) {
  std::string uri;
  try {
    uri = base::readOnlySqliteUri(path);
  } catch (const base::FileError& e) {
    throw StudyError(path, e.message());
  }
  Db d;
  d.path_ = path;
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  d.db_.reset(db);
  if (rc != SQLITE_OK)
    throw StudyError(path, std::string("cannot open read-only: ") + sqlite3_errstr(rc));
  sqlite3_busy_timeout(db, kBusyTimeoutMs);
  return d;
}

void Db::configure() {
  sqlite3_extended_result_codes(db_.get(), 1);
  sqlite3_busy_timeout(db_.get(), kBusyTimeoutMs);
  exec("PRAGMA journal_mode=WAL");
  exec("PRAGMA synchronous=FULL");
  exec("PRAGMA foreign_keys=ON");
}

void Db::fail(const std::string& what) const {
  throw StudyError(path_, what + ": " + sqlite3_errmsg(db_.get()));
}

void Db::exec(const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db_.get(), sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err != nullptr ? err : sqlite3_errmsg(db_.get());
    sqlite3_free(err);
    throw StudyError(path_,
                     std::string("cannot run '") + std::string(sql).substr(0, 40) + "...': " + msg);
  }
}

Statement Db::prepare(const char* sql, bool persistent) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v3(db_.get(), sql, -1, persistent ? SQLITE_PREPARE_PERSISTENT : 0, &s,
                         nullptr) != SQLITE_OK)
    fail(std::string("cannot prepare '") + sql + "'");
  return Statement(s);
}

void Db::each(const char* sql, const std::function<void(const Statement&)>& row) {
  Statement s = prepare(sql);
  Statement::Step step;
  while ((step = s.step()) == Statement::Step::kRow) row(s);
  if (step != Statement::Step::kDone) fail(std::string("cannot read '") + sql + "'");
}

int Db::run(Statement& s, const std::string& row) {
  const int rc = sqlite3_step(s.get());
  const int changed = sqlite3_changes(db_.get());
  const std::string msg = rc == SQLITE_DONE ? "" : sqlite3_errmsg(db_.get());
  sqlite3_reset(s.get());
  sqlite3_clear_bindings(s.get());
  if (rc != SQLITE_DONE) throw StudyError(path_, "cannot write " + row + ": " + msg);
  return changed;
}

void Db::transaction(const std::function<void()>& fn) {
  if (in_transaction_) throw StudyError(path_, "transaction() is not nestable");
  exec("BEGIN IMMEDIATE");
  in_transaction_ = true;
  try {
    fn();
  } catch (...) {
    in_transaction_ = false;
    sqlite3_exec(db_.get(), "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  in_transaction_ = false;
  exec("COMMIT");
}

}  // namespace gesturelab::study
