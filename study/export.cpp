#include "study/export.h"

#include <sqlite3.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string_view>

#include "study/error.h"
#include "study/store.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;

struct DbClose {
  void operator()(sqlite3* db) const { sqlite3_close_v2(db); }
};
struct StmtFinalize {
  void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
};
using Db = std::unique_ptr<sqlite3, DbClose>;
using Stmt = std::unique_ptr<sqlite3_stmt, StmtFinalize>;

// RFC 4180: a field with a comma, quote, CR or LF is quoted, its quotes doubled.
std::string csvField(const std::string& v) {
  if (v.find_first_of(",\"\r\n") == std::string::npos) return v;
  std::string out = "\"";
  for (const char c : v) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

bool hasTable(sqlite3* db, const char* table) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1", -1,
                         &s, nullptr) != SQLITE_OK)
    return false;
  Stmt stmt(s);
  sqlite3_bind_text(s, 1, table, -1, SQLITE_STATIC);
  return sqlite3_step(s) == SQLITE_ROW;
}

// A file: URI of `path` with `query` (every byte outside the unreserved set percent-encoded).
std::string fileUri(const std::string& path, const std::string& query) {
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

constexpr const char* kColumns[] = {"participant_id",
                                    "external_id",
                                    "study_id",
                                    "session_id",
                                    "list",
                                    "trial_idx",
                                    "kind",
                                    "stimulus_ids",
                                    "utterance",
                                    "correct_dimension",
                                    "correct_direction",
                                    "intent",
                                    "answered_at",
                                    "rt_ms",
                                    "dimension",
                                    "direction",
                                    "ranking",
                                    "plays",
                                    "attention_passed",
                                    "dimension_correct",
                                    "direction_correct"};

}  // namespace

std::string exportResponsesCsv(sqlite3* db, const std::string& path) {
  for (const char* t : {"participants", "trials", "responses"})
    if (!hasTable(db, t))
      throw StudyError(path, std::string("not a study database (no ") + t + " table)");
  // A simulated study has no sessions table and may lack stimuli: those columns are then empty.
  const bool sessions = hasTable(db, "sessions");
  const bool stimuli = hasTable(db, "stimuli");
  std::string sql =
      "SELECT r.participant_id, p.external_id, " +
      std::string(sessions ? "s.study_id, s.session_id, s.list, " : "NULL, NULL, NULL, ") +
      "r.trial_idx, t.kind, t.stimulus_ids, " + (stimuli ? "st.utterance, " : "NULL, ") +
      "t.correct_dimension, t.correct_direction, t.intent, "
      "r.answered_at, r.rt_ms, r.dimension, r.direction, r.ranking, r.plays, r.attention_passed, "
      "CASE WHEN t.correct_dimension IS NULL THEN NULL ELSE r.dimension = t.correct_dimension END, "
      "CASE WHEN t.correct_direction IS NULL THEN NULL "
      "ELSE r.dimension = t.correct_dimension AND r.direction = t.correct_direction END "
      "FROM responses r JOIN trials t ON t.participant_id = r.participant_id AND t.idx = "
      "r.trial_idx JOIN participants p ON p.id = r.participant_id " +
      std::string(sessions ? "LEFT JOIN sessions s ON s.participant_id = r.participant_id " : "") +
      (stimuli ? "LEFT JOIN stimuli st ON st.id = json_extract(t.stimulus_ids, '$[0]') " : "") +
      "ORDER BY p.rowid, r.trial_idx";
  sqlite3_stmt* raw = nullptr;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &raw, nullptr) != SQLITE_OK)
    throw StudyError(path, std::string("cannot read the responses: ") + sqlite3_errmsg(db));
  Stmt s(raw);
  std::string out;
  for (std::size_t i = 0; i < std::size(kColumns); ++i)
    out += (i ? "," : "") + std::string(kColumns[i]);
  out += "\r\n";
  int rc;
  while ((rc = sqlite3_step(raw)) == SQLITE_ROW) {
    for (int c = 0; c < static_cast<int>(std::size(kColumns)); ++c) {
      if (c) out += ',';
      const unsigned char* v = sqlite3_column_text(raw, c);
      if (v != nullptr)
        out += csvField(std::string(reinterpret_cast<const char*>(v),
                                    static_cast<std::size_t>(sqlite3_column_bytes(raw, c))));
    }
    out += "\r\n";
  }
  if (rc != SQLITE_DONE)
    throw StudyError(path, std::string("cannot read the responses: ") + sqlite3_errmsg(db));
  return out;
}

std::string exportResponsesCsvFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw StudyError(path, "no such file");
  if (!fs::is_regular_file(path, ec)) throw StudyError(path, "not a regular file");
  // The header (sqlite.org/fileformat.html section 1.3): the magic string; bytes 18 and 19 (the
  // write and read format versions) are 2 for a WAL database.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw StudyError(path, "cannot be read");
  char header[100] = {};
  in.read(header, sizeof header);
  if (in.gcount() < 100 ||
      std::string_view(header, 16) != std::string_view("SQLite format 3\0", 16))
    throw StudyError(path, "not a SQLite database (not a study database)");
  std::string query = "mode=ro";
  if (header[18] == 2 || header[19] == 2) {
    const bool has_wal = fs::exists(path + "-wal", ec);
    const bool has_shm = fs::exists(path + "-shm", ec);
    if (has_wal && !has_shm)
      throw StudyError(path,
                       "a WAL database with a -wal file but no -shm (not closed cleanly); reading "
                       "it would create the -shm beside it: open it once with the study runner "
                       "or sqlite3 to recover it");
    if (!has_wal) query += "&immutable=1";
  }
  sqlite3* raw = nullptr;
  const int rc = sqlite3_open_v2(fileUri(path, query).c_str(), &raw,
                                 SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
  Db db(raw);
  if (rc != SQLITE_OK)
    throw StudyError(path, std::string("cannot open read-only: ") + sqlite3_errstr(rc));
  sqlite3_busy_timeout(raw, kBusyTimeoutMs);
  return exportResponsesCsv(raw, path);
}

}  // namespace gesturelab::study
