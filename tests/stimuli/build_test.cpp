// The builder without rendering (stimuli/build.h, stimuli/build_plan.h): the shards' selection,
// the plan (what a build would make, from the records in its folder), the dry run as the plan's
// estimate, and the options refused before anything is written.
#include "stimuli/build.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include "base/file_io.h"
#include "stimuli/build_plan.h"
#include "stimuli/error.h"
#include "stimuli/manifest.h"
#include "stimuli/sha256.h"
#include "tests/stimuli/stimuli_fixture.h"
#include "tests/temp_dir.h"

namespace gesturelab::stimuli {
namespace {

// The command-line tests' set: Fig. 2 at 128x96, 7 clips, 10 composites, 6 pairs.
Loaded tiny() { return load(test_data::sourcePath("tests/stimuli/data/tiny.xml")); }

// Shards: every job in exactly one shard's own list, each shard self-contained.
TEST(Shards, CoverTheSetAndAreSelfContained) {
  const Loaded l = builtin("paper");
  for (int n : {1, 2, 3, 7}) {
    std::map<std::string, int> composite_count;
    std::set<std::string> clips, pairs, rankings;
    for (int k = 1; k <= n; ++k) {
      const Selection s = selectShard(l.x, {k, n});
      std::set<std::string> mine(s.clips.begin(), s.clips.end());
      for (const std::string& c : s.composites) {
        ++composite_count[c];
        const CompositeJob& job = *std::find_if(l.x.composites.begin(), l.x.composites.end(),
                                                [&](const CompositeJob& j) { return j.id == c; });
        for (const std::string& m : job.members) EXPECT_TRUE(mine.count(m)) << c << " " << m;
      }
      clips.insert(s.clips.begin(), s.clips.end());
      pairs.insert(s.pairs.begin(), s.pairs.end());
      rankings.insert(s.rankings.begin(), s.rankings.end());
    }
    EXPECT_EQ(clips.size(), l.x.clips.size()) << n;
    EXPECT_EQ(composite_count.size(), l.x.composites.size()) << n;
    for (const auto& [id, count] : composite_count) EXPECT_EQ(count, 1) << id;
    EXPECT_EQ(pairs.size(), l.x.pairs.size()) << n;
    EXPECT_EQ(rankings.size(), l.x.rankings.size()) << n;
  }
  EXPECT_THROW(parseShard("0/3"), StimuliError);
  EXPECT_THROW(parseShard("4/3"), StimuliError);
  EXPECT_THROW(parseShard("2"), StimuliError);
  EXPECT_EQ(parseShard("2/3").index, 2);
}

// Into an empty folder the plan builds every file and measures every pair; the dry run is its
// estimate, and writes nothing.
TEST(BuildPlan, EmptyFolderBuildsEverythingAndTheDryRunIsItsEstimate) {
  const Loaded l = tiny();
  testing::TempDir dir("gesturelab_stimuli");
  BuildOptions o;
  o.out_dir = dir.file("set");
  o.jobs = 2;
  const BuildPlan plan = planBuild(l.set, l.inputs, o);
  const auto primary =
      std::count_if(l.x.clips.begin(), l.x.clips.end(), [](const ClipJob& c) { return c.primary; });
  EXPECT_EQ(static_cast<long>(plan.clips.size()), primary);
  EXPECT_EQ(plan.composites.size(), l.x.composites.size());
  EXPECT_EQ(plan.differences.size(), l.x.pairs.size());
  EXPECT_EQ(plan.clips_skipped + plan.composites_skipped, 0);
  EXPECT_EQ(plan.jobs, 2u);
  EXPECT_EQ(plan.state_path, dir.file("set/.stimuli-state.json"));

  const BuildResult estimate = estimateBuild(plan, l.set, l.inputs);
  ASSERT_EQ(estimate.planned.size(), plan.clips.size() + plan.composites.size());
  EXPECT_EQ(estimate.planned.front(),
            "clip " + plan.clips.front()->id + " -> " + plan.clips.front()->path);
  EXPECT_EQ(estimate.planned.back(),
            "composite " + plan.composites.back()->id + " -> " + plan.composites.back()->path);
  EXPECT_EQ(estimate.differences_measured, static_cast<int>(l.x.pairs.size()));
  EXPECT_GT(estimate.estimated_seconds, 0);
  // Twice the workers, half the time.
  o.jobs = 1;
  EXPECT_DOUBLE_EQ(estimateBuild(planBuild(l.set, l.inputs, o), l.set, l.inputs).estimated_seconds,
                   2 * estimate.estimated_seconds);

  o.jobs = 2;
  o.dry_run = true;
  const BuildResult dry = buildSet(l.set, l.inputs, o);
  EXPECT_EQ(dry.planned, estimate.planned);
  EXPECT_EQ(dry.estimated_seconds, estimate.estimated_seconds);
  EXPECT_EQ(dry.differences_measured, estimate.differences_measured);
  EXPECT_FALSE(dry.manifest_written);
  EXPECT_FALSE(std::filesystem::exists(o.out_dir));
}

// A folder whose manifest lists every file with its SHA-256 (a merged set: no state file) is up
// to date, file by file; a changed file is planned again, and nothing is written.
TEST(BuildPlan, FilesMatchingTheManifestAreUpToDate) {
  const Loaded l = tiny();
  testing::TempDir dir("gesturelab_stimuli");
  Manifest m;
  const auto write = [&](const std::string& path, const std::string& bytes) {
    std::filesystem::create_directories(std::filesystem::path(dir.file(path)).parent_path());
    base::writeFileAtomic(dir.file(path), bytes);
    return sha256Hex(bytes);
  };
  for (const ClipJob& c : l.x.clips) {
    ManifestClip mc;
    mc.id = c.id;
    mc.path = c.path;
    mc.sha256 = write(c.path, "clip " + c.path);
    mc.input_hash = c.input_hash;
    mc.still = c.still;
    mc.still_sha256 = write(c.still, "still " + c.still);
    m.clips.push_back(mc);
  }
  for (const CompositeJob& c : l.x.composites) {
    ManifestComposite mc;
    mc.id = c.id;
    mc.path = c.path;
    mc.sha256 = write(c.path, "composite " + c.id);
    mc.input_hash = c.input_hash;
    m.composites.push_back(mc);
  }
  base::writeFileAtomic(dir.file(kManifestName), manifestJson(m));
  const std::vector<std::string> before = dir.entries();
  BuildOptions o;
  o.out_dir = dir.path().string();
  const BuildPlan plan = planBuild(l.set, l.inputs, o);
  EXPECT_TRUE(plan.clips.empty());
  EXPECT_TRUE(plan.composites.empty());
  EXPECT_EQ(plan.composites_skipped, static_cast<int>(l.x.composites.size()));
  EXPECT_TRUE(plan.state_changed);  // the records gained the files' sizes and times
  // The manifest has no differences: every pair is measured.
  EXPECT_EQ(plan.differences.size(), l.x.pairs.size());

  const ClipJob& changed = *plan.expansion.clips.begin();
  write(changed.path, "another clip");
  const BuildPlan again = planBuild(l.set, l.inputs, o);
  ASSERT_EQ(again.clips.size(), 1u);
  EXPECT_EQ(again.clips.front()->path, changed.path);
  EXPECT_EQ(again.clips_skipped, plan.clips_skipped - 1);
  EXPECT_EQ(dir.entries(), before);
}

// Options that cannot be built with are refused before anything is written.
TEST(BuildPlan, BadOptionsWriteNothing) {
  const Loaded l = tiny();
  testing::TempDir dir("gesturelab_stimuli");
  std::ofstream(dir.file("file")) << "x";
  const auto refused = [&](BuildOptions o, const std::string& what) {
    try {
      planBuild(l.set, l.inputs, o);
      ADD_FAILURE() << "no error: " << what;
    } catch (const StimuliError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  BuildOptions o;
  refused(o, "--out: no output folder given");
  o.out_dir = dir.file("file");
  refused(o, "exists and is not a folder");
  o.out_dir = dir.file("set");
  o.min_difference_px = -1;
  refused(o, "--min-difference: must be a finite number of pixels >= 0");
  o.min_difference_px = std::numeric_limits<double>::quiet_NaN();
  refused(o, "--min-difference");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"file"});
}

}  // namespace
}  // namespace gesturelab::stimuli
