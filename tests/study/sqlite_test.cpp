// study/sqlite.h, the study layer's SQLite wrapper: the connection set-up every study connection
// shares, errors that name the file and the SQL or row, a write that fails leaving its statement
// usable, transactions that roll back on an exception and refuse to nest.
#include "study/sqlite.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "study/error.h"
#include "temp_dir.h"

namespace gesturelab::study {
namespace {

// A database file with one table, opened and configured as the study code does.
struct Fixture {
  testing::TempDir dir{"gesturelab_sqlite"};
  std::string path = dir.file("t.sqlite");
  Db db = make();

  Db make() {
    std::ofstream(path).flush();  // Db::open never creates; an empty file is an empty database
    Db d = Db::open(path);
    d.configure();
    d.exec("CREATE TABLE t(k TEXT PRIMARY KEY, n INTEGER NOT NULL, x REAL, note TEXT)");
    return d;
  }
  std::vector<std::string> keys() {
    std::vector<std::string> out;
    db.each("SELECT k FROM t ORDER BY k", [&](const Statement& s) { out.push_back(s.textOr(0)); });
    return out;
  }
};

std::string messageOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const StudyError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Sqlite, ConfigureSetsEveryStudyPragma) {
  Fixture f;
  const std::vector<std::pair<const char*, std::string>> expected = {
      {"PRAGMA journal_mode", "wal"}, {"PRAGMA synchronous", "2"}, {"PRAGMA foreign_keys", "1"}};
  for (const auto& [pragma, value] : expected) {
    std::string got;
    f.db.each(pragma, [&](const Statement& s) { got = s.textOr(0); });
    EXPECT_EQ(got, value) << pragma;
  }
}

TEST(Sqlite, WriteBindsInOrderAndReadsBackEveryType) {
  Fixture f;
  Statement ins = f.db.prepare("INSERT INTO t(k, n, x, note) VALUES(?1, ?2, ?3, ?4)", true);
  EXPECT_EQ(f.db.write(ins, "t (k='a')", std::string("a"), std::int64_t{7}, 2.5,
                       std::optional<std::string>("it's \"quoted\"")),
            1);
  EXPECT_EQ(f.db.write(ins, "t (k='b')", std::string("b"), std::int64_t{-3},
                       std::optional<double>(), std::optional<std::string>()),
            1);
  struct Row {
    std::string k;
    std::int64_t n;
    std::optional<double> x;
    std::optional<std::string> note;
  };
  std::vector<Row> rows;
  f.db.each("SELECT k, n, x, note FROM t ORDER BY k", [&](const Statement& s) {
    rows.push_back({s.textOr(0), s.int64(1), s.real(2), s.text(3)});
  });
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].n, 7);
  EXPECT_EQ(rows[0].x, 2.5);
  EXPECT_EQ(rows[0].note, "it's \"quoted\"");
  EXPECT_EQ(rows[1].n, -3);
  EXPECT_FALSE(rows[1].x.has_value());
  EXPECT_FALSE(rows[1].note.has_value());
}

TEST(Sqlite, ErrorsNameTheFileAndWhatFailed) {
  Fixture f;
  Statement ins = f.db.prepare("INSERT INTO t(k, n) VALUES(?1, ?2)");
  f.db.write(ins, "t (k='a')", std::string("a"), std::int64_t{1});
  const struct {
    std::function<void()> fn;
    std::string starts;  // after "PATH: "
  } cases[] = {
      {[&] { f.db.write(ins, "t (k='a')", std::string("a"), std::int64_t{2}); },
       "cannot write t (k='a'): UNIQUE constraint failed: t.k"},
      {[&] { f.db.prepare("SELEC k FROM t"); }, "cannot prepare 'SELEC k FROM t': "},
      {[&] { f.db.exec("DROP TABLE no_such_table_with_a_long_name_indeed"); },
       "cannot run 'DROP TABLE no_such_table_with_a_long_nam...': no such table"},
      {[&] { f.db.each("SELECT k FROM nowhere", [](const Statement&) {}); },
       "cannot prepare 'SELECT k FROM nowhere': no such table: nowhere"},
      {[&] { Db::open(f.dir.file("absent.sqlite")); }, "cannot open: "},
  };
  for (const auto& c : cases) {
    const std::string m = messageOf(c.fn);
    EXPECT_NE(m.find(c.starts), std::string::npos) << m;
    EXPECT_EQ(m.rfind(f.dir.path().string(), 0), 0u) << m;
  }
  // The failed write reset its statement: the next one succeeds.
  EXPECT_EQ(f.db.write(ins, "t (k='b')", std::string("b"), std::int64_t{3}), 1);
  EXPECT_EQ(f.keys(), (std::vector<std::string>{"a", "b"}));
}

TEST(Sqlite, TransactionCommitsOrRollsBackAndDoesNotNest) {
  Fixture f;
  Statement ins = f.db.prepare("INSERT INTO t(k, n) VALUES(?1, ?2)");
  f.db.transaction([&] {
    f.db.write(ins, "t (k='a')", std::string("a"), std::int64_t{1});
    f.db.write(ins, "t (k='b')", std::string("b"), std::int64_t{2});
  });
  EXPECT_THROW(f.db.transaction([&] {
    f.db.write(ins, "t (k='c')", std::string("c"), std::int64_t{3});
    throw StudyError("stop");
  }),
               StudyError);
  EXPECT_EQ(messageOf([&] { f.db.transaction([&] { f.db.transaction([] {}); }); }),
            f.path + ": transaction() is not nestable");
  // Neither the rolled-back row nor anything of the refused nesting is there; the connection
  // takes a new transaction.
  EXPECT_EQ(f.keys(), (std::vector<std::string>{"a", "b"}));
  f.db.transaction([&] { f.db.write(ins, "t (k='d')", std::string("d"), std::int64_t{4}); });
  EXPECT_EQ(f.keys(), (std::vector<std::string>{"a", "b", "d"}));
}

}  // namespace
}  // namespace gesturelab::study
