// `stimuli check` and `stimuli merge` (stimuli/build.h) on shard folders made by hand: a file
// that differs from its manifest, the union of the shards, and the shards that do not merge.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "base/file_io.h"
#include "stimuli/build.h"
#include "stimuli/error.h"
#include "stimuli/manifest.h"
#include "stimuli/sha256.h"
#include "tests/stimuli/stimuli_fixture.h"
#include "tests/temp_dir.h"

namespace gesturelab::stimuli {
namespace {

namespace fs = std::filesystem;

// A clip entry whose file (and still) `dir` holds, with the bytes named after the id.
ManifestClip clipIn(const std::string& dir, const std::string& id) {
  ManifestClip c;
  c.id = id;
  c.path = "clips/" + id + ".mp4";
  c.still = "stills/" + id + ".png";
  for (const auto& [path, sha] : {std::pair{c.path, &c.sha256}, {c.still, &c.still_sha256}}) {
    fs::create_directories(fs::path(dir) / fs::path(path).parent_path());
    base::writeFileAtomic((fs::path(dir) / path).string(), "bytes of " + path);
    *sha = sha256Hex("bytes of " + path);
  }
  return c;
}

// Shard K of N of set "s", with the clips `ids`.
Manifest shardIn(const std::string& dir, const std::string& shard,
                 const std::vector<std::string>& ids) {
  Manifest m;
  m.set = "s";
  m.program = kVersion;
  m.set_hash = sha256Hex("s");
  m.shard = shard;
  m.min_difference_px = 5;
  m.video = {128, 96, 25, 23, "veryfast"};
  for (const std::string& id : ids) m.clips.push_back(clipIn(dir, id));
  base::writeFileAtomic((fs::path(dir) / kManifestName).string(), manifestJson(m));
  return m;
}

std::string errorOf(const std::vector<std::string>& dirs, const std::string& out) {
  try {
    mergeSets(dirs, out);
  } catch (const StimuliError& e) {
    return e.what();
  }
  return "";
}

TEST(Check, NamesTheFilesThatDifferOrAreMissing) {
  testing::TempDir dir("gesturelab_stimuli");
  shardIn(dir.path().string(), "1/1", {"a", "b"});
  EXPECT_TRUE(checkSet(dir.path().string()).empty());
  base::writeFileAtomic(dir.file("clips/a.mp4"), "other bytes");
  fs::remove(dir.file("stills/b.png"));
  EXPECT_EQ(checkSet(dir.path().string()),
            (std::vector<std::string>{"clips/a.mp4: SHA-256 differs from the manifest (clip a)",
                                      "stills/b.png: missing (still of clip b)"}));
}

// The merged folder holds the union of the shards' entries (a clip in both once) and files.
TEST(Merge, TakesTheUnionOfTheShards) {
  testing::TempDir dir("gesturelab_stimuli");
  const std::string one = dir.file("1"), two = dir.file("2"), out = dir.file("merged");
  shardIn(one, "1/2", {"a", "shared"});
  shardIn(two, "2/2", {"b", "shared"});
  mergeSets({one, two}, out);
  const Manifest m = readManifest((fs::path(out) / kManifestName).string());
  ASSERT_EQ(m.clips.size(), 3u);
  EXPECT_EQ(m.clips[0].id, "a");
  EXPECT_EQ(m.clips[1].id, "b");
  EXPECT_EQ(m.clips[2].id, "shared");
  EXPECT_FALSE(m.shard);
  EXPECT_TRUE(checkSet(out).empty());
  EXPECT_TRUE(fs::exists(fs::path(out) / kPreviewName));
}

TEST(Merge, RefusesShardsThatDoNotMakeOneSet) {
  testing::TempDir dir("gesturelab_stimuli");
  const std::string one = dir.file("1"), two = dir.file("2"), out = dir.file("merged");
  shardIn(one, "1/2", {"a"});
  Manifest m = shardIn(two, "2/2", {"b"});
  EXPECT_NE(errorOf({one}, out).find("shard(s) 2 of 2 are missing"), std::string::npos);
  EXPECT_NE(errorOf({one, one}, out).find("shard 1 is given twice"), std::string::npos);
  m.set = "t";
  base::writeFileAtomic((fs::path(two) / kManifestName).string(), manifestJson(m));
  EXPECT_NE(errorOf({one, two}, out).find("is a build of another set"), std::string::npos);
  m.set = "s";
  m.clips.push_back(m.clips.front());
  m.clips.back().id = "a";
  m.clips.back().utterance = "other";
  base::writeFileAtomic((fs::path(two) / kManifestName).string(), manifestJson(m));
  EXPECT_NE(errorOf({one, two}, out).find("clip 'a' conflicts with the same id in another shard"),
            std::string::npos);
  base::writeFileAtomic(dir.file("1/clips/a.mp4"), "tampered");
  EXPECT_NE(errorOf({one, two}, out).find("fails its check (1 problem(s))"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace gesturelab::stimuli
