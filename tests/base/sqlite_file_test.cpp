// The read-only URI of a SQLite file and the checks before it, over a table of files (written by
// hand: only the 100-byte header matters here).
#include "base/sqlite_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "base/file_io.h"
#include "tests/temp_dir.h"

namespace gesturelab::base {
namespace {

// A file with a SQLite header whose format version bytes (18, 19) are `version`: 1 rollback
// journal, 2 WAL.
void writeHeader(const std::string& path, char version) {
  std::string header(100, '\0');
  header.replace(0, 16, std::string("SQLite format 3\0", 16));
  header[18] = header[19] = version;
  std::ofstream(path, std::ios::binary) << header << std::string(400, '\0');
}

void touch(const std::string& path) { std::ofstream(path) << "x"; }

std::string errorOf(const std::string& path) {
  try {
    readOnlySqliteUri(path);
  } catch (const FileError& e) {
    EXPECT_EQ(e.path(), path);
    return e.message();
  }
  return "";
}

TEST(ReadOnlySqliteUriTest, RefusesWhatIsNotAReadableClosedDatabase) {
  const testing::TempDir dir("gesturelab_sqlite_file");
  std::ofstream(dir.file("empty.sqlite"));
  std::ofstream(dir.file("notes.txt"))
      << "not a database at all, but long enough to have 100 bytes "
         "of header, so that only the magic string says so.";
  writeHeader(dir.file("crashed.sqlite"), 2);
  touch(dir.file("crashed.sqlite-wal"));
  std::filesystem::create_directory(dir.file("folder.sqlite"));
  const struct {
    std::string file, message;
  } cases[] = {
      {"missing.sqlite", "no such file"},
      {"folder.sqlite", "not a regular file"},
      {"empty.sqlite", "empty file: not a GestureLab study database"},
      {"notes.txt", "not a SQLite database"},
      {"crashed.sqlite", "a WAL database with a -wal file but no -shm"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    EXPECT_EQ(errorOf(dir.file(c.file)).rfind(c.message, 0), 0u) << errorOf(dir.file(c.file));
  }
  EXPECT_TRUE(std::filesystem::exists(dir.file("crashed.sqlite-wal")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("crashed.sqlite-shm"))) << "nothing written beside";
}

TEST(ReadOnlySqliteUriTest, ImmutableOnlyForACleanlyClosedWalDatabase) {
  const testing::TempDir dir("gesturelab_sqlite_file");
  writeHeader(dir.file("rollback.sqlite"), 1);
  writeHeader(dir.file("closed.sqlite"), 2);
  writeHeader(dir.file("open.sqlite"), 2);
  touch(dir.file("open.sqlite-wal"));
  touch(dir.file("open.sqlite-shm"));
  const std::string root = "file:" + std::filesystem::absolute(dir.path()).string() + "/";
  EXPECT_EQ(readOnlySqliteUri(dir.file("rollback.sqlite")), root + "rollback.sqlite?mode=ro");
  EXPECT_EQ(readOnlySqliteUri(dir.file("closed.sqlite")),
            root + "closed.sqlite?mode=ro&immutable=1");
  EXPECT_EQ(readOnlySqliteUri(dir.file("open.sqlite")), root + "open.sqlite?mode=ro");
}

TEST(ReadOnlySqliteUriTest, PercentEncodesWhatAUriWouldReadOtherwise) {
  const testing::TempDir dir("gesturelab_sqlite_file");
  const std::string name = "a b?c#d%e&f.sqlite";
  writeHeader(dir.file(name), 1);
  const std::string uri = readOnlySqliteUri(dir.file(name));
  EXPECT_NE(uri.find("/a%20b%3Fc%23d%25e%26f.sqlite?mode=ro"), std::string::npos) << uri;
  // A relative path comes out absolute (a ':' in it cannot be taken for a URI scheme).
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  writeHeader("x:y.sqlite", 1);
  const std::string relative = readOnlySqliteUri("x:y.sqlite");
  std::filesystem::current_path(cwd);
  EXPECT_EQ(relative.rfind("file:/", 0), 0u) << relative;
  EXPECT_NE(relative.find("/x%3Ay.sqlite?mode=ro"), std::string::npos) << relative;
}

}  // namespace
}  // namespace gesturelab::base
