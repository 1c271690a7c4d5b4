// The animation JSON contract of docs/formats.md: the field names, a lossless round trip, and
// errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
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

// Every field the reader needs: without it, an error naming the file and the field, never a
// default. The geometry GestureLab has always written (the solar plexus, each frame's root,
// shoulders and finger curls, the skeleton's end sites, every joint of a frame's rotations) is
// needed too: read as zeros it would silently move the features and the comparison.
TEST(AnimationJson, EveryRequiredFieldMissingIsAnErrorNamingIt) {
  const nlohmann::json full = animationToJson(sample());
  ASSERT_GT(full.at("frames").size(), 3u);
  ASSERT_FALSE(full.at("gestures").empty());
  ASSERT_FALSE(full.at("skeleton").empty());
  struct Case {
    std::string field;                         // as the message names it
    std::function<void(nlohmann::json&)> cut;  // removes it
  };
  const auto erase = [](const std::string& key) {
    return [key](nlohmann::json& j) { j.erase(key); };
  };
  const auto eraseIn = [](std::function<nlohmann::json&(nlohmann::json&)> at,
                          const std::string& key) {
    return [at, key](nlohmann::json& j) { at(j).erase(key); };
  };
  const auto frame3 = [](nlohmann::json& j) -> nlohmann::json& { return j["frames"][3]; };
  const auto word2 = [](nlohmann::json& j) -> nlohmann::json& { return j["speech"]["words"][2]; };
  const auto gesture0 = [](nlohmann::json& j) -> nlohmann::json& { return j["gestures"][0]; };
  const std::vector<Case> cases = {
      {"fps", erase("fps")},
      {"duration", erase("duration")},
      {"expressivity", erase("expressivity")},
      {"expressivity.pwr",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["expressivity"]; }, "pwr")},
      {"solar_plexus", erase("solar_plexus")},
      {"speech", erase("speech")},
      {"speech.words",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["speech"]; }, "words")},
      {"speech.words[2].text", eraseIn(word2, "text")},
      {"speech.words[2].start", eraseIn(word2, "start")},
      {"speech.words[2].end", eraseIn(word2, "end")},
      {"gestures", erase("gestures")},
      {"gestures[0].id", eraseIn(gesture0, "id")},
      {"gestures[0].hands", eraseIn(gesture0, "hands")},
      {"gestures[0].phases", eraseIn(gesture0, "phases")},
      {"gestures[0].phases[1].type",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["gestures"][0]["phases"][1]; },
               "type")},
      {"gestures[0].stroke_ends", eraseIn(gesture0, "stroke_ends")},
      {"gestures[0].retracts", eraseIn(gesture0, "retracts")},
      {"skeleton[4].name",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["skeleton"][4]; }, "name")},
      {"skeleton[4].offset",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["skeleton"][4]; }, "offset")},
      {"skeleton[4].end_site",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["skeleton"][4]; }, "end_site")},
      {"frames", erase("frames")},
      {"frames[3].t", eraseIn(frame3, "t")},
      {"frames[3].root", eraseIn(frame3, "root")},
      {"frames[3].wrist_l", eraseIn(frame3, "wrist_l")},
      {"frames[3].elbow_r", eraseIn(frame3, "elbow_r")},
      {"frames[3].shoulder_r", eraseIn(frame3, "shoulder_r")},
      {"frames[3].shoulder_l", eraseIn(frame3, "shoulder_l")},
      {"frames[3].hand_closure_l", eraseIn(frame3, "hand_closure_l")},
      {"frames[3].finger_curl_r", eraseIn(frame3, "finger_curl_r")},
      {"frames[3].finger_curl_l", eraseIn(frame3, "finger_curl_l")},
      {"frames[3].joints.r_elbow",
       eraseIn([](nlohmann::json& j) -> nlohmann::json& { return j["frames"][3]["joints"]; },
               "r_elbow")},
  };
  for (const Case& c : cases) {
    nlohmann::json j = full;
    c.cut(j);
    const SynthError e = testing::expectSynthError([&] { animationFromJson(j, "bad.json"); },
                                                   "animation JSON without " + c.field);
    EXPECT_EQ(e.location().file, "bad.json") << c.field;
    EXPECT_NE(e.message().find("missing required field " + c.field), std::string::npos)
        << c.field << ": " << e.what();
  }
}

// A field of the wrong type names the field and what it should be.
TEST(AnimationJson, AWrongTypeNamesTheField) {
  const nlohmann::json full = animationToJson(sample());
  struct Case {
    std::string field, expected;
    std::function<void(nlohmann::json&)> spoil;
  };
  const std::vector<Case> cases = {
      {"fps", "an integer", [](nlohmann::json& j) { j["fps"] = 25.5; }},
      {"duration", "a number", [](nlohmann::json& j) { j["duration"] = "long"; }},
      {"solar_plexus", "an [x, y, z] array of numbers",
       [](nlohmann::json& j) {
         j["solar_plexus"] = nlohmann::json::array({0.0, 1.2});
       }},
      {"frames[3].shoulder_l", "an [x, y, z] array of numbers",
       [](nlohmann::json& j) {
         j["frames"][3]["shoulder_l"] = nlohmann::json::array({0, "a", 1});
       }},
      {"gestures[0].retracts", "true or false",
       [](nlohmann::json& j) { j["gestures"][0]["retracts"] = 1; }},
      {"speech.words", "an array", [](nlohmann::json& j) { j["speech"]["words"] = 3; }},
      {"frames[3]", "an object", [](nlohmann::json& j) { j["frames"][3] = 7; }},
  };
  for (const Case& c : cases) {
    nlohmann::json j = full;
    c.spoil(j);
    const SynthError e = testing::expectSynthError([&] { animationFromJson(j, "bad.json"); },
                                                   "animation JSON with a bad " + c.field);
    EXPECT_EQ(e.location().file, "bad.json") << c.field;
    EXPECT_NE(e.message().find(c.field + " must be " + c.expected), std::string::npos)
        << c.field << ": " << e.what();
  }
}

// What formats.md documents as optional reads without it, with the documented default.
TEST(AnimationJson, OptionalFieldsKeepTheirDefaults) {
  nlohmann::json j = animationToJson(sample());
  for (const char* key : {"utterance", "model"}) j.erase(key);
  for (auto& w : j["speech"]["words"]) {
    w.erase("stress");
    w.erase("accent");
  }
  for (auto& g : j["gestures"])
    for (const char* key :
         {"prototype", "tag_intensity", "affiliate_word", "retract_hands", "retract_fractions"})
      g.erase(key);
  for (auto& f : j["frames"]) f.erase("blink");
  const Animation a = animationFromJson(j, "old.json");
  EXPECT_EQ(a.utterance, "");
  EXPECT_EQ(a.model, Model::GestureLab);
  EXPECT_EQ(a.speech.words[2].stress_time, a.speech.words[2].start);
  EXPECT_EQ(a.gestures[0].tag_intensity, 0.5);
  EXPECT_EQ(a.gestures[0].affiliate_word, -1);
  // Without a skeleton there are no joint rotations to read.
  j.erase("skeleton");
  const Animation bare = animationFromJson(j, "old.json");
  EXPECT_TRUE(bare.skeleton.joints.empty());
  EXPECT_TRUE(bare.frames[0].euler.empty());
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
