// The server's files (study/media.h) without a server: MIME types, the page directory's
// traversal rules, the stimulus files by SHA-256, and Range: which ranges are satisfiable, a 416
// with its Content-Range, and the bytes of a 206 as httplib would send them.
#include "study/media.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "study/server.h"
#include "temp_dir.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

void write(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

// The ranges httplib makes of a Range header (what the server's handlers see in req.ranges).
std::vector<ByteRange> ranges(const std::string& header) {
  httplib::Ranges r;
  EXPECT_TRUE(httplib::detail::parse_range_header(header, r)) << header;
  return {r.begin(), r.end()};
}

TEST(MediaTest, MimeTypesOfTheServedExtensionsOnly) {
  EXPECT_STREQ(mimeType(".mp4"), "video/mp4");
  EXPECT_STREQ(mimeType(".png"), "image/png");
  EXPECT_STREQ(mimeType(".html"), "text/html; charset=utf-8");
  EXPECT_STREQ(mimeType(".js"), "application/javascript; charset=utf-8");
  EXPECT_STREQ(mimeType(".css"), "text/css; charset=utf-8");
  EXPECT_STREQ(mimeType(".json"), "application/json; charset=utf-8");
  EXPECT_STREQ(mimeType(".svg"), "image/svg+xml");
  EXPECT_STREQ(mimeType(".txt"), "text/plain; charset=utf-8");
  for (const char* ext : {".MP4", ".Js", ".sh", ".php", "", ".", "mp4", ".mp4 "})
    EXPECT_EQ(mimeType(ext), nullptr) << ext;
}

TEST(MediaTest, PageFilesStayInsideTheDirectory) {
  TempDir tmp("gesturelab_media");
  const fs::path web = tmp.path() / "web";
  write(web / "index.html", "<p>");
  write(web / "app.js", "1");
  write(web / "vendor" / "Sortable.min.js", "2");
  write(web / ".hidden.txt", "3");
  write(web / "run.sh", "4");
  write(tmp.path() / "secret.txt", "5");
  fs::create_directories(web / "sub.txt");  // a directory with a served extension
  fs::create_symlink(tmp.path() / "secret.txt", web / "out.txt");
  fs::create_symlink(web / "app.js", web / "in.js");  // a link that stays inside
  const std::string dir = fs::canonical(web).string();

  const auto served = pageFile(dir, "app.js");
  ASSERT_TRUE(served);
  EXPECT_EQ(served->path, dir + "/app.js");
  EXPECT_STREQ(served->mime, "application/javascript; charset=utf-8");
  ASSERT_TRUE(pageFile(dir, "vendor/Sortable.min.js"));
  ASSERT_TRUE(pageFile(dir, "in.js"));
  EXPECT_EQ(pageFile(dir, "in.js")->path, dir + "/app.js");
  for (const char* name :
       {"../secret.txt", "vendor/../app.js", "./app.js", ".hidden.txt", "out.txt", "run.sh",
        "missing.js", "sub.txt", "", "vendor/", "vendor/vendor/x.js", "/etc/hostname",
        "vendor/.x.js", "a/b.js", "-x.js"})
    EXPECT_FALSE(pageFile(dir, name)) << name;
  EXPECT_FALSE(pageFile("", "app.js"));  // no page directory: no pages
}

TEST(MediaTest, StimulusFilesByTheirHashAndOwnExtension) {
  StimulusSet set;
  SetEntry clip;
  clip.id = "c";
  clip.path = "clips/c.mp4";
  clip.resolved = "/set/clips/c.mp4";
  clip.sha256 = std::string(64, 'a');
  SetEntry still = clip;
  still.id = "s";
  still.path = "stills/s.png";
  still.resolved = "/set/stills/s.png";
  still.sha256 = std::string(64, 'b');
  SetEntry odd = clip;
  odd.id = "o";
  odd.path = "o.webm";
  odd.sha256 = std::string(64, 'c');
  set.entries = {clip, still, odd};
  set.by_sha256 = {{clip.sha256, 0}, {still.sha256, 1}, {odd.sha256, 2}};

  const auto f = mediaFile(set, clip.sha256, ".mp4");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->path, "/set/clips/c.mp4");
  EXPECT_STREQ(f->mime, "video/mp4");
  EXPECT_STREQ(mediaFile(set, still.sha256, ".png")->mime, "image/png");
  EXPECT_FALSE(mediaFile(set, clip.sha256, ".png"));  // another extension
  EXPECT_FALSE(mediaFile(set, std::string(64, 'd'), ".mp4"));
  EXPECT_FALSE(mediaFile(set, odd.sha256, ".webm"));  // not a served type
  EXPECT_EQ(mediaUrl(clip), "/media/" + clip.sha256 + ".mp4");
  EXPECT_EQ(mediaUrl(still), "/media/" + still.sha256 + ".png");
}

TEST(MediaTest, RangeEdgeCases) {
  EXPECT_TRUE(rangeSatisfiable({}, 0));  // no Range: the whole (even empty) file
  EXPECT_TRUE(rangeSatisfiable(ranges("bytes=0-0"), 1));
  EXPECT_TRUE(rangeSatisfiable(ranges("bytes=0-99"), 10));  // last beyond the end: clipped
  EXPECT_TRUE(rangeSatisfiable(ranges("bytes=9-"), 10));    // the last byte
  EXPECT_FALSE(rangeSatisfiable(ranges("bytes=10-"), 10));  // first at the end
  EXPECT_FALSE(rangeSatisfiable(ranges("bytes=10-20"), 10));
  EXPECT_TRUE(rangeSatisfiable(ranges("bytes=-5"), 10));   // a suffix
  EXPECT_TRUE(rangeSatisfiable(ranges("bytes=-50"), 10));  // a suffix longer than the file
  EXPECT_FALSE(rangeSatisfiable(ranges("bytes=-0"), 10));  // an empty suffix
  EXPECT_FALSE(rangeSatisfiable(ranges("bytes=-5"), 0));   // any suffix of an empty file
  EXPECT_FALSE(rangeSatisfiable(ranges("bytes=0-"), 0));
  EXPECT_TRUE(rangeSatisfiable(ranges("bytes=20-30,2-3"), 10));  // one overlapping is enough
  EXPECT_FALSE(rangeSatisfiable(ranges("bytes=20-30,40-"), 10));
}

TEST(MediaTest, SendFileAnswersRangeOutsideTheFileWith416AndItsSize) {
  TempDir tmp("gesturelab_media");
  write(tmp.path() / "f.mp4", "0123456789");
  httplib::Request req;
  req.ranges = {{10, -1}};
  httplib::Response res;
  sendFile(req, res, tmp.file("f.mp4"), "video/mp4", "no-cache");
  EXPECT_EQ(res.status, 416);
  EXPECT_EQ(res.get_header_value("Content-Range"), "bytes */10");
  EXPECT_EQ(nlohmann::json::parse(res.body)["error"], "range_not_satisfiable");
  EXPECT_FALSE(res.content_provider_);

  httplib::Response missing;
  sendFile(httplib::Request{}, missing, tmp.file("none.mp4"), "video/mp4", "no-cache");
  EXPECT_EQ(missing.status, 404);
  EXPECT_EQ(nlohmann::json::parse(missing.body)["error"], "not_found");
}

TEST(MediaTest, SendFileServesThePiecesHttplibAsksFor) {
  TempDir tmp("gesturelab_media");
  std::string bytes;
  for (std::size_t k = 0; k < kMediaPieceBytes + 1000; ++k)
    bytes += static_cast<char>('a' + k % 26);
  write(tmp.path() / "f.mp4", bytes);
  httplib::Request req;
  req.ranges = ranges("bytes=5-");
  httplib::Response res;
  sendFile(req, res, tmp.file("f.mp4"), "video/mp4", "public, max-age=31536000, immutable");
  EXPECT_EQ(res.get_header_value("Accept-Ranges"), "bytes");
  EXPECT_EQ(res.get_header_value("Cache-Control"), "public, max-age=31536000, immutable");
  EXPECT_EQ(res.get_header_value("Content-Type"), "video/mp4");
  ASSERT_TRUE(res.content_provider_);
  EXPECT_EQ(res.content_length_, bytes.size());  // httplib cuts the range out of the whole
  // Reading from an offset gives at most one piece of the file's bytes there.
  std::string got;
  httplib::DataSink sink;
  sink.write = [&](const char* d, std::size_t n) {
    got.append(d, n);
    return true;
  };
  ASSERT_TRUE(res.content_provider_(5, bytes.size() - 5, sink));
  EXPECT_EQ(got, bytes.substr(5, kMediaPieceBytes));
  got.clear();
  ASSERT_TRUE(res.content_provider_(kMediaPieceBytes + 5, 995, sink));
  EXPECT_EQ(got, bytes.substr(kMediaPieceBytes + 5, 995));
  EXPECT_FALSE(res.content_provider_(bytes.size(), 1, sink));  // past the end: nothing to send
}

}  // namespace
}  // namespace gesturelab::study
