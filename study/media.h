// The files the server sends (docs/study-runner.md, "Media and pages"): the MIME types it serves
// by extension, the page directory's rules against path traversal, the stimulus files by their
// SHA-256, and a file's bytes with HTTP Range (206, and 416 for a range outside the file).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "study/manifest.h"

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace gesturelab::study {

// The routes' patterns: a page file's name (one name or vendor/NAME; the name rules are
// pageFile's), a stimulus file's SHA-256 and extension.
inline constexpr const char* kStaticRoute = R"(/static/((?:vendor/)?[A-Za-z0-9_][A-Za-z0-9_.-]*))";
inline constexpr const char* kMediaRoute = R"(/media/([0-9a-f]{64})(\.[a-z0-9]+))";

// The MIME type the runner serves a file with, by its extension (".mp4"); null for any other
// extension, which is not served.
const char* mimeType(const std::string& ext);

struct ServedFile {
  std::string path;  // absolute
  const char* mime;
};

// The page directory's file `name` (`web_dir` canonical; empty: none): a name of
// [A-Za-z0-9_] then [A-Za-z0-9_.-] (no `/`, no `..`, no leading dot), optionally under
// `vendor/`, with a served extension, that resolves (symlinks included) to a regular file inside
// the directory. nullopt otherwise (the route's 404).
std::optional<ServedFile> pageFile(const std::string& web_dir, const std::string& name);

// The set's file with this SHA-256, when `ext` is that file's own extension and a served one.
std::optional<ServedFile> mediaFile(const StimulusSet& set, const std::string& sha256,
                                    const std::string& ext);
// The URL a participant's browser gets for an entry: /media/<sha256><its extension>.
std::string mediaUrl(const SetEntry& entry);

// A byte range as httplib parses a Range header: (first, last), first -1 for a suffix of `last`
// bytes, last -1 for "to the end".
using ByteRange = std::pair<ssize_t, ssize_t>;
// Whether any of the ranges overlaps a file of `size` bytes (RFC 9110 section 14: a range set
// none of whose ranges does is 416). An empty set (no Range header) is satisfiable.
bool rangeSatisfiable(const std::vector<ByteRange>& ranges, std::int64_t size);

// The file's bytes as the response: read with pread() in kMediaPieceBytes pieces by a content
// provider, so that httplib applies the request's Range (206 with Content-Range); with
// `Accept-Ranges: bytes` and the given Cache-Control. A range outside the file is 416
// range_not_satisfiable with `Content-Range: bytes */SIZE`; a file that cannot be read is 404.
void sendFile(const httplib::Request& req, httplib::Response& res, const std::string& path,
              const char* mime, const char* cache_control);

}  // namespace gesturelab::study
