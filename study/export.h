// The study database's long-format export (docs/study-runner.md, "CSV export"): one row per
// response, joined with its trial, its session and the stimuli's metadata. One implementation
// for both `GET /admin/export.csv` (over the running server's connection) and `gesturelab study
// export` (over a read-only connection of its own), so the two give the same bytes.
#pragma once

#include <string>

struct sqlite3;

namespace gesturelab::study {

// The CSV (RFC 4180 quoting, "\r\n" line ends, a header row) of the open database `db`; `path`
// names it in errors. Works on databases without the runner's tables (a simulated study): the
// session columns are then empty. Throws StudyError naming `path` when a query fails.
std::string exportResponsesCsv(sqlite3* db, const std::string& path);

// Opens `db_path` read-only without creating anything beside it (as `gesturelab analyze` does:
// a WAL database with a -wal and a -shm is read through them, one with neither with
// immutable=1, one with a -wal but no -shm is refused) and exports it. Throws StudyError naming
// the file when it is missing, not a SQLite database, or not a study database (no participants,
// trials or responses table).
std::string exportResponsesCsvFile(const std::string& db_path);

}  // namespace gesturelab::study
