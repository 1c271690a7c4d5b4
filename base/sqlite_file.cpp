#include "base/sqlite_file.h"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

#include "base/file_io.h"

namespace gesturelab::base {

namespace fs = std::filesystem;

std::string readOnlySqliteUri(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw FileError(path, "no such file");
  if (!fs::is_regular_file(path, ec)) throw FileError(path, "not a regular file");
  // The header (sqlite.org/fileformat.html section 1.3): the magic string; bytes 18 and 19 (the
  // write and read format versions) are 2 for a WAL database.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError(path, "cannot be read");
  char header[100] = {};
  in.read(header, sizeof header);
  const std::streamsize got = in.gcount();
  if (got == 0) throw FileError(path, "empty file: not a GestureLab study database");
  if (got < 100 || std::string_view(header, 16) != std::string_view("SQLite format 3\0", 16))
    throw FileError(path, "not a SQLite database");
  std::string query = "mode=ro";
  if (header[18] == 2 || header[19] == 2) {
    const bool has_wal = fs::exists(path + "-wal", ec);
    const bool has_shm = fs::exists(path + "-shm", ec);
    if (has_wal && !has_shm)
      throw FileError(path,
                      "a WAL database with a -wal file but no -shm (not closed cleanly); reading "
                      "it would create the -shm beside it: open it once with the study runner or "
                      "sqlite3 to recover it");
    // Closed cleanly: everything is in the main file, and immutable=1 keeps SQLite from
    // creating a -wal and -shm beside it.
    if (!has_wal) query += "&immutable=1";
  }
  // Absolute, so that a relative path with a ':' cannot be read as a URI scheme.
  const std::string abs = fs::absolute(path).lexically_normal().string();
  std::string uri = "file:";
  for (const unsigned char c : abs) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      uri += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "%%%02X", c);
      uri += buf;
    }
  }
  return uri + "?" + query;
}

}  // namespace gesturelab::base
