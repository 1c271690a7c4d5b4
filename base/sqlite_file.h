// Reading a SQLite database file without writing anything beside it, for the two readers of a
// study database (the analysis and the study export): the checks on the file and the URI that
// they open it with (SQLite itself is theirs to link; this module only looks at the file).
#pragma once

#include <string>

namespace gesturelab::base {

// The file: URI for opening `path` read-only (sqlite3_open_v2 with SQLITE_OPEN_READONLY |
// SQLITE_OPEN_URI): the absolute path, every byte outside RFC 3986's unreserved set and '/'
// percent-encoded, with "mode=ro", plus "immutable=1" for a WAL database that was closed cleanly
// (no -wal file), so that SQLite creates no -wal or -shm beside it.
// Throws FileError(path, ...) when the file does not exist, is not a regular file, cannot be
// read, is empty, is not a SQLite database, or is a WAL database with a -wal file but no -shm
// (it was not closed cleanly, and reading it would create the -shm).
std::string readOnlySqliteUri(const std::string& path);

}  // namespace gesturelab::base
