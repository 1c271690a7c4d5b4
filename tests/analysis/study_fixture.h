// Helpers of the analysis and study suites: a study database made from SQL text, a file's
// SHA-256, the source tree's fixtures, and a CSV parser for the report's tables.
#pragma once

#include <openssl/evp.h>
#include <sqlite3.h>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/file_io.h"

namespace gesturelab::testing {

inline std::string sourcePath(const std::string& relative) {
  return std::string(GESTURELAB_SOURCE_DIR) + "/" + relative;
}

// Runs `sql` on a new database file at `path` (created; rollback journal unless the SQL says
// otherwise). Throws std::runtime_error with SQLite's message.
inline void makeDatabase(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) !=
      SQLITE_OK) {
    sqlite3_close(db);
    throw std::runtime_error("cannot create " + path);
  }
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  const std::string msg = err != nullptr ? err : "";
  sqlite3_free(err);
  sqlite3_close(db);
  if (rc != SQLITE_OK) throw std::runtime_error("SQL failed on " + path + ": " + msg);
}

// Lower-case hex SHA-256 of the file's bytes (OpenSSL's EVP interface).
inline std::string sha256(const std::string& path) {
  const std::string bytes = base::readFile(path);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("EVP_Digest failed");
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (unsigned int i = 0; i < len; ++i) {
    out += hex[digest[i] >> 4];
    out += hex[digest[i] & 15];
  }
  return out;
}

// RFC 4180 CSV: rows of fields (quoted fields may hold commas, quotes and line breaks).
inline std::vector<std::vector<std::string>> parseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, any = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
      any = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\n') {
      row.push_back(field);
      rows.push_back(row);
      row.clear();
      field.clear();
      any = false;
    } else {
      field += c;
      any = true;
    }
  }
  if (any || !row.empty()) {
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace gesturelab::testing
