// The animation JSON contract of docs/formats.md: the field names, a lossless round trip, and
// errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "synth/export.h"
#include "synth/features.h"
#include "tests/synth/error_expect.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

namespace fs = std::filesystem;

Animation sample() {
  Expressivity e = testing::defaultAgent().defaults;
  e.oac = 1.0;
  e.rep = 1.0;
  return testing::synthesizeBuiltin("fig2", e);
}

TEST(AnimationJson, HasTheContractFields) {
  const Animation a = sample();
  const nlohmann::json j = animationToJson(a);
  EXPECT_EQ(j.at("fps"), 25);
  EXPECT_DOUBLE_EQ(j.at("duration").get<double>(), a.duration);
  for (const char* d : {"oac", "spc", "tmp", "flt", "pwr", "rep"})
    EXPECT_TRUE(j["expressivity"].contains(d)) << d;
  const auto& words = j.at("speech").at("words");
  ASSERT_EQ(words.size(), 7u);
  for (const char* k : {"text", "start", "end", "stress"}) EXPECT_TRUE(words[3].contains(k)) << k;
  EXPECT_EQ(words[3]["accent"], "Hstar");
  ASSERT_FALSE(j.at("gestures").empty());
  for (const char* k : {"id", "hands", "tag_intensity", "phases", "stroke_ends", "retracts"})
    EXPECT_TRUE(j["gestures"][0].contains(k)) << k;
  EXPECT_TRUE(j["gestures"][0]["phases"][0].contains("type"));
  ASSERT_EQ(j.at("frames").size(), a.frames.size());
  const auto& f = j["frames"][10];
  for (const char* k : {"t", "joints", "wrist_r", "wrist_l", "elbow_r", "elbow_l", "hand_closure_r",
                        "hand_closure_l"})
    EXPECT_TRUE(f.contains(k)) << k;
  EXPECT_TRUE(f["joints"].contains("r_shoulder"));
  EXPECT_EQ(f["joints"]["r_shoulder"].size(), 3u);
  EXPECT_DOUBLE_EQ(f["t"].get<double>(), 10.0 / 25.0);
}

TEST(AnimationJson, RoundTripsThroughAFile) {
  Animation a = sample();
  for (size_t i = 0; i < a.frames.size(); i += 7) a.frames[i].blink = 1.0 / (1.0 + double(i));
  const fs::path dir = fs::temp_directory_path() / "gesturelab_json_test";
  fs::create_directories(dir);
  const std::string path = (dir / "a.json").string();
  writeAnimationJson(a, path);
  const Animation b = readAnimationJson(path);
  ASSERT_EQ(b.frames.size(), a.frames.size());
  ASSERT_EQ(b.gestures.size(), a.gestures.size());
  for (size_t i = 0; i < a.frames.size(); ++i) {
    for (int s = 0; s < 2; ++s) {
      EXPECT_EQ(b.frames[i].wrist[s], a.frames[i].wrist[s]);
      EXPECT_EQ(b.frames[i].elbow[s], a.frames[i].elbow[s]);
      EXPECT_EQ(b.frames[i].hand_closure[s], a.frames[i].hand_closure[s]);
    }
    EXPECT_EQ(b.frames[i].blink, a.frames[i].blink);
    ASSERT_EQ(b.frames[i].euler.size(), a.frames[i].euler.size());
    for (size_t k = 0; k < a.frames[i].euler.size(); ++k)
      EXPECT_EQ(b.frames[i].euler[k], a.frames[i].euler[k]);
  }
  // The features of the file equal those of the animation it came from.
  const auto fa = featureList(computeFeatures(a)), fb = featureList(computeFeatures(b));
  for (size_t i = 0; i < fa.size(); ++i)
    EXPECT_DOUBLE_EQ(fa[i].second, fb[i].second) << fa[i].first;
  fs::remove_all(dir);
}

TEST(AnimationJson, BlinkIsOptionalAndChecked) {
  const Animation a = sample();
  nlohmann::json j = animationToJson(a);
  for (const auto& f : j.at("frames")) EXPECT_TRUE(f.contains("blink"));
  // A file written before the field existed reads with open eyes.
  for (auto& f : j["frames"]) f.erase("blink");
  const Animation old = animationFromJson(j, "old.json");
  ASSERT_EQ(old.frames.size(), a.frames.size());
  for (const AnimationFrame& f : old.frames) EXPECT_EQ(f.blink, 0.0);
  // Out of range: an error naming the file, the frame and the field.
  for (const double bad : {-0.1, 1.5}) {
    j["frames"][3]["blink"] = bad;
    const SynthError e =
        testing::expectSynthError([&] { animationFromJson(j, "bad.json"); }, "blink out of range");
    EXPECT_EQ(e.location().file, "bad.json");
    EXPECT_NE(e.message().find("frames[3].blink"), std::string::npos) << e.what();
  }
}

TEST(AnimationJson, ErrorsNameTheFileAndChangeNothing) {
  const fs::path dir = fs::temp_directory_path() / "gesturelab_json_err";
  fs::create_directories(dir);
  {
    const std::string path = (dir / "broken.json").string();
    std::ofstream(path) << "{\n  \"fps\": 25,\n  \"duration\": \n}\n";
    try {
      readAnimationJson(path);
      FAIL() << "malformed JSON accepted";
    } catch (const SynthError& e) {
      EXPECT_EQ(e.location().file, path);
      EXPECT_EQ(e.location().line, 4);
    }
  }
  {
    const std::string path = (dir / "other.json").string();
    std::ofstream(path) << "{\"hello\": 1}";
    EXPECT_THROW(readAnimationJson(path), SynthError);
  }
  {
    // File-system failures come back as SynthError at the path, with the system's reason.
    const std::string path = (dir / "missing.json").string();
    try {
      readAnimationJson(path);
      FAIL() << "missing file accepted";
    } catch (const SynthError& e) {
      EXPECT_EQ(e.location().file, path);
      EXPECT_NE(e.message().find("No such file or directory"), std::string::npos) << e.what();
    }
  }
  const Animation a = sample();
  EXPECT_THROW(writeAnimation(a, (dir / "x.mp3").string()), SynthError);
  EXPECT_FALSE(fs::exists(dir / "x.mp3"));
  const std::string nowhere = (dir / "no" / "such" / "a.json").string();
  try {
    writeAnimationJson(a, nowhere);
    FAIL() << "wrote into a missing folder";
  } catch (const SynthError& e) {
    EXPECT_EQ(e.location().file, nowhere);
  }
  EXPECT_FALSE(fs::exists(dir / "no"));
  size_t leftovers = 0;
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().filename().string().find(".tmp") != std::string::npos) ++leftovers;
  EXPECT_EQ(leftovers, 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gesturelab::synth
