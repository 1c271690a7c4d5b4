// The screen-space comparison (synth/compare.h): identical animations differ by exactly 0, a
// copy moved 10 cm sideways by the projection's own measure, the measure is symmetric, frames at
// rest do not count, the errors name what is wrong, and a real manipulation (spc +1 on the Gurley
// Brown utterance) is visible.
#include "synth/compare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <map>
#include <string>
#include <vector>

#include "synth/camera.h"
#include "synth/error.h"
#include "synth/features.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

const Animation& animation(const std::string& name, const std::string& dim = "", double v = 0) {
  static std::map<std::string, Animation> cache;
  const std::string key = name + "/" + dim + "=" + std::to_string(v);
  auto it = cache.find(key);
  if (it == cache.end()) {
    Expressivity e = testing::defaultAgent().defaults;
    if (!dim.empty()) e[dim] = v;
    it = cache.emplace(key, testing::synthesizeBuiltin(name, e)).first;
  }
  return it->second;
}

// Whether frame k of `a` has a wrist more than `threshold` from its frame-0 position, from the
// wrist positions the synthesis stored (not the comparison's forward kinematics).
bool away(const Animation& a, std::size_t k, double threshold) {
  for (int h = 0; h < 2; ++h)
    if (glm::distance(a.frames[k].wrist[h], a.frames[0].wrist[h]) > threshold) return true;
  return false;
}

// Throws and the message contains every one of `parts`.
void expectError(const Animation& a, const Animation& b, const CompareOptions& o,
                 const std::vector<std::string>& parts) {
  try {
    compareAnimations(a, b, o);
    ADD_FAILURE() << "no error; expected one naming " << parts.front();
  } catch (const SynthError& e) {
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

TEST(CompareTest, IdenticalAnimationsDifferByExactlyZero) {
  for (const std::string& name : testing::builtinUtteranceNames()) {
    const Animation& a = animation(name, "spc", 1.0);
    const ScreenDifference d = compareAnimations(a, a);
    EXPECT_GT(d.frames_compared, 0) << name;
    EXPECT_EQ(d.frames_total, static_cast<int>(a.frames.size()));
    EXPECT_EQ(d.mean_px, 0.0);
    EXPECT_EQ(d.wrist_px, 0.0);
    EXPECT_EQ(d.p95_px, 0.0);
    EXPECT_EQ(d.max_px, 0.0);
    EXPECT_EQ(d.hand_px[0], 0.0);
    EXPECT_EQ(d.hand_px[1], 0.0);
    EXPECT_EQ(d.closure_diff, 0.0);
    ASSERT_EQ(d.features.size(), featureList(computeFeatures(a)).size());
    for (const FeatureDelta& f : d.features) EXPECT_EQ(f.delta, 0.0) << f.name;
  }
}

TEST(CompareTest, ACopyMovedTenCentimetresSidewaysDiffersByItsProjection) {
  const double kShift = 0.10;  // m, +x
  for (const std::string& name : testing::builtinUtteranceNames()) {
    const Animation& a = animation(name);
    Animation b = a;
    for (AnimationFrame& f : b.frames) f.root.x += kShift;
    for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
      CompareOptions o;
      o.width = w;
      o.height = h;
      const ScreenDifference d = compareAnimations(a, b, o);
      // Expected, from the stored wrists and the projection: the frames where A's wrists move
      // (B's move alike), and there the pixel distance of each wrist from its shifted copy.
      double expected = 0;
      int frames = 0;
      for (std::size_t k = 0; k < a.frames.size(); ++k) {
        if (!away(a, k, o.rest_threshold)) continue;
        ++frames;
        double sum = 0;
        for (const glm::dvec3& p : a.frames[k].wrist)
          sum += glm::distance(projectToPixels(p, w, h),
                               projectToPixels(p + glm::dvec3(kShift, 0, 0), w, h));
        expected += sum / 2;
      }
      ASSERT_GT(frames, 0) << name;
      EXPECT_EQ(d.frames_compared, frames) << name;
      EXPECT_NEAR(d.wrist_px, expected / frames, 1e-6) << name << " " << w << "x" << h;
      // Every point moves by 10 cm at its depth: between what 10 cm is at 0.5 m behind and
      // 1 m in front of the plane z = 0.
      const double at_plane = glm::distance(projectToPixels({0, kCameraHeight, 0}, w, h),
                                            projectToPixels({kShift, kCameraHeight, 0}, w, h));
      EXPECT_GT(d.mean_px, at_plane * kCameraDistance / (kCameraDistance + 0.5)) << name;
      EXPECT_LT(d.mean_px, at_plane * kCameraDistance / (kCameraDistance - 1.0)) << name;
      EXPECT_LE(d.mean_px, d.max_px);
      EXPECT_EQ(d.closure_diff, 0.0);
    }
  }
}

TEST(CompareTest, TheMeasureIsSymmetricAndItsPartsAgree) {
  for (const std::string& name : testing::builtinUtteranceNames()) {
    for (const auto& [dim, v] : {std::pair{"spc", 1.0}, std::pair{"pwr", 1.0},
                                 std::pair{"tmp", -1.0}, std::pair{"oac", 1.0}}) {
      const Animation& a = animation(name);
      const Animation& b = animation(name, dim, v);
      const ScreenDifference ab = compareAnimations(a, b), ba = compareAnimations(b, a);
      EXPECT_EQ(ab.frames_compared, ba.frames_compared) << name << " " << dim;
      EXPECT_NEAR(ab.mean_px, ba.mean_px, 1e-9) << name << " " << dim;
      EXPECT_NEAR(ab.wrist_px, ba.wrist_px, 1e-9);
      EXPECT_NEAR(ab.p95_px, ba.p95_px, 1e-9);
      EXPECT_NEAR(ab.max_px, ba.max_px, 1e-9);
      EXPECT_NEAR(ab.hand_px[0], ba.hand_px[0], 1e-9);
      EXPECT_NEAR(ab.hand_px[1], ba.hand_px[1], 1e-9);
      EXPECT_NEAR(ab.closure_diff, ba.closure_diff, 1e-12);
      for (std::size_t i = 0; i < ab.features.size(); ++i)
        EXPECT_DOUBLE_EQ(ab.features[i].delta, -ba.features[i].delta) << ab.features[i].name;
      // The 12-point mean is the mean of the two 6-point hand means; nothing exceeds the max.
      EXPECT_NEAR(ab.mean_px, 0.5 * (ab.hand_px[0] + ab.hand_px[1]), 1e-9);
      EXPECT_LE(ab.mean_px, ab.max_px + 1e-12);
      EXPECT_LE(ab.p95_px, ab.max_px);
      EXPECT_GE(ab.mean_px, 0.0);
    }
  }
}

TEST(CompareTest, FramesAtRestDoNotCount) {
  const Animation& a = animation("gurley_brown");
  const int r_index = a.skeleton.find("r_index1"), l_thumb = a.skeleton.find("l_thumb2");
  ASSERT_GE(r_index, 0);
  ASSERT_GE(l_thumb, 0);
  // B: A with its fingers bent further in every frame at rest (its wrists where A's are).
  Animation b = a;
  int rest_frames = 0;
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    if (away(a, k, 0.05)) continue;
    ++rest_frames;
    b.frames[k].euler[static_cast<std::size_t>(r_index)].x += 0.6;
    b.frames[k].euler[static_cast<std::size_t>(l_thumb)].x += 0.6;
    b.frames[k].hand_closure[0] = 1.0;
  }
  ASSERT_GT(rest_frames, 0);
  const ScreenDifference d = compareAnimations(a, b);
  EXPECT_EQ(d.frames_compared, static_cast<int>(a.frames.size()) - rest_frames);
  EXPECT_EQ(d.mean_px, 0.0);
  EXPECT_EQ(d.closure_diff, 0.0);
  // The same bend in the moving frames is seen.
  Animation c = a;
  for (std::size_t k = 0; k < a.frames.size(); ++k)
    if (away(a, k, 0.05)) c.frames[k].euler[static_cast<std::size_t>(r_index)].x += 0.6;
  const ScreenDifference e = compareAnimations(a, c);
  EXPECT_GT(e.mean_px, 0.1);
  EXPECT_EQ(e.wrist_px, 0.0);  // a finger bend moves no wrist
  EXPECT_GT(e.hand_px[0], 0.0);
  EXPECT_EQ(e.hand_px[1], 0.0);
  // A threshold above every excursion counts no frame, and everything is 0.
  CompareOptions far;
  far.rest_threshold = 10.0;
  const ScreenDifference none = compareAnimations(a, c, far);
  EXPECT_EQ(none.frames_compared, 0);
  EXPECT_EQ(none.mean_px, 0.0);
  EXPECT_EQ(none.max_px, 0.0);
}

TEST(CompareTest, BadInputIsAnErrorNamingTheCause) {
  const Animation& a = animation("fig2");
  CompareOptions o;
  o.label_a = "first.json";
  o.label_b = "second.json";
  Animation fps = a;
  fps.fps = 30;
  expectError(a, fps, o, {"first.json", "second.json", "25 fps", "30 fps"});
  Animation shorter = a;
  shorter.frames.pop_back();
  expectError(a, shorter, o,
              {"first.json", std::to_string(a.frames.size()), "second.json",
               std::to_string(shorter.frames.size())});
  Animation empty = a;
  empty.frames.clear();
  expectError(empty, empty, o, {"first.json", "no frames"});
  for (const std::string joint : {"r_pinky3", "l_wrist", "l_thumb3"}) {
    Animation renamed = a;
    renamed.skeleton.joints[static_cast<std::size_t>(renamed.skeleton.find(joint))].name = "x";
    expectError(a, renamed, o, {"second.json", "'" + joint + "'"});
  }
  Animation short_pose = a;
  short_pose.frames[3].euler.pop_back();
  expectError(short_pose, a, o, {"frame 3", "first.json", "joint rotations"});
  CompareOptions bad = o;
  bad.width = 0;
  expectError(a, a, bad, {"0x480"});
  bad = o;
  bad.rest_threshold = -0.1;
  expectError(a, a, bad, {"rest threshold"});
  bad.rest_threshold = std::nan("");
  expectError(a, a, bad, {"rest threshold"});
}

TEST(CompareTest, MoreSpatialExtentIsVisibleOnTheGurleyBrownUtterance) {
  const ScreenDifference d =
      compareAnimations(animation("gurley_brown"), animation("gurley_brown", "spc", 1.0));
  EXPECT_GT(d.mean_px, 5.0);
  EXPECT_GT(d.wrist_px, 5.0);
  EXPECT_GT(d.frames_compared, d.frames_total / 4);
}

TEST(CompareTest, EveryDimensionHasItsFeaturesInTheFeatureList) {
  const auto list = featureList(MotionFeatures{});
  for (std::string_view dim : Expressivity::kNames) {
    const std::vector<std::string> names = dimensionFeatures(dim);
    EXPECT_FALSE(names.empty()) << dim;
    for (const std::string& n : names) {
      bool found = false;
      for (const auto& [name, value] : list) found = found || name == n;
      EXPECT_TRUE(found) << dim << ": " << n;
    }
  }
  EXPECT_THROW(dimensionFeatures("speed"), SynthError);
}

}  // namespace
}  // namespace gesturelab::synth
