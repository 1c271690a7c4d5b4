// The study layer's one SQLite wrapper (study::Store and study::RunnerDb both use it): a
// connection (Db) and a prepared statement (Statement), each released with its object, and the
// few operations both need: configure the connection, run SQL text, prepare, bind, step, read a
// column, and write a bound row. Every failure throws StudyError whose subject is the database
// file and whose message names what failed (the SQL, or the row's table and key) and SQLite's
// own message. Not thread-safe: one Db per thread (SQLite serialises writers across
// connections).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

struct sqlite3;
struct sqlite3_stmt;

namespace gesturelab::study {

// A prepared statement, finalized with the object.
class Statement {
 public:
  Statement() = default;
  explicit Statement(sqlite3_stmt* s);
  Statement(Statement&&) noexcept = default;
  Statement& operator=(Statement&&) noexcept = default;
  ~Statement() = default;

  sqlite3_stmt* get() const { return s_.get(); }

  // Parameters are 1-based, as in SQLite; text is copied (SQLITE_TRANSIENT).
  void bind(int i, const std::string& v);
  void bind(int i, std::int64_t v);
  void bind(int i, double v);
  void bindNull(int i);
  template <class T>
  void bind(int i, const std::optional<T>& v) {
    if (v) {
      bind(i, *v);
    } else {
      bindNull(i);
    }
  }

  enum class Step { kRow, kDone, kError };
  // Advances the statement; kError leaves SQLite's message on the connection (Db::fail).
  Step step();

  // Columns of the current row, 0-based; NULL reads as nullopt (textOr: as "").
  std::optional<std::string> text(int col) const;
  std::string textOr(int col) const;
  std::optional<std::int64_t> integer(int col) const;
  std::int64_t int64(int col) const;  // NULL reads as 0
  std::optional<double> real(int col) const;

 private:
  struct Finalize {
    void operator()(sqlite3_stmt* s) const;
  };
  std::unique_ptr<sqlite3_stmt, Finalize> s_;
};

// One connection to a database file, closed (sqlite3_close_v2) with the object.
class Db {
 public:
  // Opens the existing file `path` for reading and writing (never creates it); throws
  // StudyError(path, "cannot open: MESSAGE").
  static Db open(const std::string& path);
  // Opens the existing database file `path` read-only without writing anything beside it
  // (base::readOnlySqliteUri: its checks, and immutable=1 for a cleanly closed WAL database),
  // with the busy timeout kBusyTimeoutMs; throws StudyError(path, the check's message) or
  // StudyError(path, "cannot open read-only: MESSAGE").
  static Db openReadOnly(const std::string& path);
  Db(Db&&) noexcept = default;
  Db& operator=(Db&&) noexcept = default;
  ~Db() = default;

  sqlite3* get() const { return db_.get(); }
  const std::string& path() const { return path_; }

  // Sets the connection up as every study connection is: extended result codes, the busy
  // timeout kBusyTimeoutMs (store.h), WAL journal, synchronous=FULL, foreign keys enforced.
  void configure();

  // Throws StudyError(path, what + ": " + SQLite's message).
  [[noreturn]] void fail(const std::string& what) const;
  // Runs SQL text (one or more statements); throws "cannot run 'FIRST 40 CHARACTERS...': MSG".
  void exec(const char* sql);
  // Prepares one statement (persistent: it is kept for many uses, SQLITE_PREPARE_PERSISTENT);
  // throws "cannot prepare 'SQL': MSG".
  Statement prepare(const char* sql, bool persistent = false);
  // Prepares and steps a query, calling `row` for each row; throws "cannot read 'SQL': MSG".
  void each(const char* sql, const std::function<void(const Statement&)>& row);
  // Steps a bound insert or update to its end, then resets it and clears its bindings (also when
  // it failed); returns the rows it changed. Throws "cannot write ROW: MSG", where `row` names
  // the table and the row's key, e.g. "responses (participant_id='p-1', trial_idx=3)".
  int run(Statement& s, const std::string& row);
  // Binds `values` to the parameters 1, 2, ... in order, then run(s, row).
  template <class... Values>
  int write(Statement& s, const std::string& row, const Values&... values) {
    int i = 0;
    (s.bind(++i, values), ...);
    return run(s, row);
  }

  // Runs `fn` in one transaction (BEGIN IMMEDIATE): committed when it returns, rolled back when
  // it throws (the exception propagates). Not nestable: a nested call throws StudyError.
  void transaction(const std::function<void()>& fn);

 private:
  struct Close {
    void operator()(sqlite3* db) const;
  };
  Db() = default;
  std::string path_;
  std::unique_ptr<sqlite3, Close> db_;
  bool in_transaction_ = false;
};

}  // namespace gesturelab::study
