#include "study/media.h"

#include <fcntl.h>
#include <httplib.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <map>
#include <memory>

#include "study/http_reply.h"
#include "study/server.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;

// A page file's name: [A-Za-z0-9_] then [A-Za-z0-9_.-], optionally under vendor/ (kStaticRoute).
bool pageName(const std::string& name) {
  static const std::string kVendor = "vendor/";
  const std::string base = name.rfind(kVendor, 0) == 0 ? name.substr(kVendor.size()) : name;
  const auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
  if (base.empty() || !word(base[0])) return false;
  return std::all_of(base.begin() + 1, base.end(),
                     [&](char c) { return word(c) || c == '.' || c == '-'; });
}

// A file being served: its descriptor (closed with the last copy of the provider) and the buffer
// each piece is read into. pread() at the piece's offset needs no seek, and kMediaPieceBytes per
// piece (rather than httplib's 4 KiB or a stream's 64 KiB) keeps the system calls per megabyte
// few: the bench's media figure.
struct OpenFile {
  int fd = -1;
  std::vector<char> buffer;
  explicit OpenFile(const std::string& path)
      : fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)), buffer(kMediaPieceBytes) {}
  ~OpenFile() {
    if (fd >= 0) ::close(fd);
  }
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
};

}  // namespace

const char* mimeType(const std::string& ext) {
  static const std::map<std::string, const char*> kTypes = {
      {".mp4", "video/mp4"},
      {".png", "image/png"},
      {".html", "text/html; charset=utf-8"},
      {".js", "application/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json; charset=utf-8"},
      {".svg", "image/svg+xml"},
      {".txt", "text/plain; charset=utf-8"}};
  const auto it = kTypes.find(ext);
  return it == kTypes.end() ? nullptr : it->second;
}

std::optional<ServedFile> pageFile(const std::string& web_dir, const std::string& name) {
  if (web_dir.empty() || !pageName(name)) return std::nullopt;
  const char* mime = mimeType(fs::path(name).extension().string());
  if (mime == nullptr) return std::nullopt;
  // The resolved path must still lie inside the directory (no symlink out).
  std::error_code ec;
  const std::string full = fs::canonical(fs::path(web_dir) / name, ec).string();
  if (ec || full.rfind(web_dir + "/", 0) != 0 || !fs::is_regular_file(full)) return std::nullopt;
  return ServedFile{full, mime};
}

std::optional<ServedFile> mediaFile(const StimulusSet& set, const std::string& sha256,
                                    const std::string& ext) {
  const auto it = set.by_sha256.find(sha256);
  if (it == set.by_sha256.end()) return std::nullopt;
  const SetEntry& e = set.entries[it->second];
  const std::string own = fs::path(e.path).extension().string();
  const char* mime = mimeType(own);
  if (own != ext || mime == nullptr) return std::nullopt;
  return ServedFile{e.resolved, mime};
}

std::string mediaUrl(const SetEntry& e) {
  return "/media/" + e.sha256 + fs::path(e.path).extension().string();
}

bool rangeSatisfiable(const std::vector<ByteRange>& ranges, std::int64_t size) {
  if (ranges.empty()) return true;
  return std::any_of(ranges.begin(), ranges.end(), [&](const ByteRange& r) {
    return r.first >= 0 ? r.first < size : r.second > 0 && size > 0;
  });
}

void sendFile(const httplib::Request& req, httplib::Response& res, const std::string& path,
              const char* mime, const char* cache_control) {
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec) {
    sendError(res, 404, "not_found", "no such file");
    return;
  }
  // httplib would drop the connection for a range outside the file.
  if (!rangeSatisfiable(req.ranges, static_cast<std::int64_t>(size))) {
    res.set_header("Content-Range", "bytes */" + std::to_string(size));
    sendError(res, 416, "range_not_satisfiable", "the range lies outside the file");
    return;
  }
  auto file = std::make_shared<OpenFile>(path);
  if (file->fd < 0) {
    sendError(res, 404, "not_found", "cannot read the file");
    return;
  }
  res.set_header("Cache-Control", cache_control);
  res.set_header("Accept-Ranges", "bytes");
  res.set_content_provider(static_cast<std::size_t>(size), mime,
                           [file](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
                             const std::size_t n = std::min(length, file->buffer.size());
                             ssize_t got;
                             do {
                               got = ::pread(file->fd, file->buffer.data(), n,
                                             static_cast<off_t>(offset));
                             } while (got < 0 && errno == EINTR);
                             if (got <= 0) return false;
                             return sink.write(file->buffer.data(), static_cast<std::size_t>(got));
                           });
}

}  // namespace gesturelab::study
