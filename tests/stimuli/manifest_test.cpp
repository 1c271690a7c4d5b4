// The manifest (stimuli/manifest.h): its round trip, byte for byte, and its errors; SHA-256.
#include "stimuli/manifest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "stimuli/build_state.h"
#include "stimuli/difference_json.h"
#include "stimuli/error.h"
#include "stimuli/sha256.h"
#include "tests/stimuli/stimuli_fixture.h"
#include "tests/temp_dir.h"

namespace gesturelab::stimuli {
namespace {

TEST(Sha256, KnownVectors) {
  // FIPS 180-4 examples.
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  testing::TempDir dir("gesturelab_stimuli");
  std::ofstream(dir.file("f")) << "abc";
  EXPECT_EQ(sha256File(dir.file("f")), sha256Hex("abc"));
  EXPECT_THROW(sha256File(dir.file("missing")), StimuliError);
}

Difference sampleDifference() {
  Difference d;
  d.width = 320;
  d.height = 240;
  d.rest_threshold_m = 0.05;
  d.frames_compared = 209;
  d.frames_total = 250;
  d.mean_px = 11.55;
  d.wrist_px = 1.71;
  d.p95_px = 33.2;
  d.max_px = 41.5;
  d.right_hand_px = 10.25;
  d.left_hand_px = 12.75;
  d.closure_diff = 0.125;
  d.feature_deltas = {{"peak_acceleration_mps2", -1.885}, {"mean_hand_closure", 0.0}};
  return d;
}

bool sameDifference(const Difference& a, const Difference& b) {
  return a.width == b.width && a.height == b.height && a.rest_threshold_m == b.rest_threshold_m &&
         a.frames_compared == b.frames_compared && a.frames_total == b.frames_total &&
         a.mean_px == b.mean_px && a.wrist_px == b.wrist_px && a.p95_px == b.p95_px &&
         a.max_px == b.max_px && a.right_hand_px == b.right_hand_px &&
         a.left_hand_px == b.left_hand_px && a.closure_diff == b.closure_diff &&
         a.feature_deltas == b.feature_deltas;
}

// One JSON form for a difference: the state file records it as the manifest's pairs carry it,
// both read back to the same values, and a state file of the earlier form (feature deltas as
// [name, delta] pairs) still reads.
TEST(DifferenceJson, OneFormInTheManifestAndTheStateFile) {
  const Difference d = sampleDifference();
  const nlohmann::ordered_json j = differenceToJson(d);
  EXPECT_TRUE(j.at("feature_deltas").is_object());
  EXPECT_TRUE(sameDifference(differenceFromJson(j), d));

  testing::TempDir dir("gesturelab_stimuli");
  State s;
  s.differences["a b"] = d;
  const std::string text = stateJson(s);
  EXPECT_EQ(nlohmann::ordered_json::parse(text).at("differences").at("a b"), j);
  std::ofstream(dir.file("state.json")) << text;
  EXPECT_TRUE(sameDifference(readState(dir.file("state.json")).differences.at("a b"), d));

  nlohmann::ordered_json old = j;
  old["feature_deltas"] = nlohmann::ordered_json::array(
      {{"peak_acceleration_mps2", -1.885}, {"mean_hand_closure", 0.0}});
  EXPECT_TRUE(sameDifference(differenceFromJson(old), d));
  nlohmann::ordered_json old_state = nlohmann::ordered_json::parse(text);
  old_state["differences"]["a b"] = old;
  std::ofstream(dir.file("old.json")) << old_state.dump(1);
  EXPECT_TRUE(sameDifference(readState(dir.file("old.json")).differences.at("a b"), d));
}

TEST(Manifest, RoundTripsByteForByte) {
  Manifest m;
  m.set = "s";
  m.program = kVersion;
  m.set_hash = sha256Hex("s");
  m.min_difference_px = 5;
  m.video = {320, 240, 25, 23, "veryfast"};
  ManifestClip c;
  c.id = "u-spc-increase";
  c.path = "clips/u-spc-increase.mp4";
  c.sha256 = sha256Hex("c");
  c.duration = 2.48;
  c.frames = 62;
  c.utterance = "u";
  c.expressivity.spc = 1;
  c.role = "modified";
  c.dimension = "spc";
  c.direction = "increase";
  c.input_hash = sha256Hex("i");
  c.still = "stills/u-spc-increase.png";
  c.still_sha256 = sha256Hex("p");
  m.clips.push_back(c);
  ManifestPair p;
  p.id = "pair-u-neutral-spc-increase";
  p.utterance = "u";
  p.dimension = "spc";
  p.direction = "increase";
  p.order = "neutral-first";
  p.value = 1;
  p.members = {"u-neutral", "u-spc-increase"};
  p.member_hashes = {sha256Hex("a"), sha256Hex("b")};
  p.difference.mean_px = 7.25;
  p.difference.feature_deltas = {{"gesture_count", 0}, {"mean_wrist_distance_m", 0.0625}};
  m.pairs.push_back(p);
  ManifestRanking r;
  r.id = "rank-u-abrupt-1";
  r.members = {"a", "b", "c", "d"};
  r.conditions = {"neutral", "strong", "inconsistent", "slight"};
  m.rankings.push_back(r);
  c.id = "paper2005-u-neutral";
  c.model = synth::Model::Paper2005;
  m.clips.push_back(c);
  ManifestComposite k;
  k.id = "pair-paper2005-u-neutral-spc-increase";
  k.path = "composites/" + k.id + ".mp4";
  k.sha256 = sha256Hex("k");
  k.duration = 2.48;
  k.kind = "paired";
  k.layout = "side_by_side";
  k.model = synth::Model::Paper2005;
  k.members = {"paper2005-u-neutral", "u-spc-increase"};
  m.composites.push_back(k);
  p.id = "pair-paper2005-u-neutral-spc-increase";
  p.model = synth::Model::Paper2005;
  m.pairs.push_back(p);
  r.id = "rank-paper2005-u-abrupt-1";
  r.model = synth::Model::Paper2005;
  m.rankings.push_back(r);
  const std::string text = manifestJson(m);
  const Manifest back = parseManifest(text, "m.json");
  EXPECT_EQ(manifestJson(back), text);
  ASSERT_EQ(back.clips.size(), 2u);
  EXPECT_EQ(back.clips[0].model, synth::Model::GestureLab);
  EXPECT_EQ(back.clips[1].model, synth::Model::Paper2005);
  EXPECT_EQ(back.composites.at(0).model, synth::Model::Paper2005);
  EXPECT_EQ(back.pairs.at(1).model, synth::Model::Paper2005);
  EXPECT_EQ(back.rankings.at(1).model, synth::Model::Paper2005);
  EXPECT_NE(text.find("\"model\": \"paper2005\""), std::string::npos);
  EXPECT_NE(text.find("\"model\": \"gesturelab\""), std::string::npos);
  // A manifest written before the field: every entry is gesturelab's, the only model then.
  const Manifest old = parseManifest(
      "{\"version\": 1, \"clips\": [{\"id\": \"u-neutral\", \"path\": \"clips/u.mp4\", "
      "\"sha256\": \"" +
          sha256Hex("c") +
          "\", \"duration\": 2, \"utterance\": \"u\", \"expressivity\": {\"oac\": 0.5, "
          "\"spc\": 0, \"tmp\": 0, \"flt\": 0, \"pwr\": 0, \"rep\": 0}, \"role\": "
          "\"neutral\"}]}",
      "old.json");
  EXPECT_EQ(old.clips.at(0).model, synth::Model::GestureLab);
  std::string bad = text;
  const std::string written = "\"model\": \"paper2005\"";
  bad.replace(bad.find(written), written.size(), "\"model\": \"paper2006\"");
  try {
    parseManifest(bad, "m.json");
    ADD_FAILURE() << "no error for an unknown model";
  } catch (const StimuliError& e) {
    EXPECT_NE(std::string(e.what()).find("field 'model': unknown expressivity model \"paper2006\""),
              std::string::npos)
        << e.what();
  }
  EXPECT_NE(text.find("\"dimension\": \"spc\""), std::string::npos);
  EXPECT_NE(text.find("\"intent\": null"), std::string::npos);
  try {
    parseManifest("{\"version\": 1, \"clips\": [{\"id\": \"x\"}]}", "m.json");
    ADD_FAILURE() << "no error";
  } catch (const StimuliError& e) {
    EXPECT_NE(std::string(e.what()).find("m.json: clip \"x\" has no field 'path'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace gesturelab::stimuli
