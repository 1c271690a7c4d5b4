// Expressivity dimensions (§3) and presets (§5.4).
#include "synth/expressivity.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "tests/synth/error_expect.h"
#include "tests/test_data.h"

namespace gesturelab::synth {
namespace {

using synth::testing::expectSynthError;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(Expressivity, DefaultsAreTheGenericAgent) {
  const Expressivity e;
  EXPECT_DOUBLE_EQ(e.oac, 0.5);
  for (auto name : {"spc", "tmp", "flt", "pwr", "rep"}) EXPECT_DOUBLE_EQ(e[name], 0.0) << name;
  EXPECT_NO_THROW(e.validate());
}

TEST(Expressivity, IndexByName) {
  Expressivity e;
  e["oac"] = 0.1;
  e["spc"] = 0.2;
  e["tmp"] = 0.3;
  e["flt"] = 0.4;
  e["pwr"] = 0.5;
  e["rep"] = 0.6;
  EXPECT_DOUBLE_EQ(e.oac, 0.1);
  EXPECT_DOUBLE_EQ(e.spc, 0.2);
  EXPECT_DOUBLE_EQ(e.tmp, 0.3);
  EXPECT_DOUBLE_EQ(e.flt, 0.4);
  EXPECT_DOUBLE_EQ(e.pwr, 0.5);
  EXPECT_DOUBLE_EQ(e.rep, 0.6);
  const Expressivity& c = e;
  for (std::size_t i = 0; i < Expressivity::kNames.size(); ++i) {
    EXPECT_DOUBLE_EQ(c[Expressivity::kNames[i]], 0.1 * static_cast<double>(i + 1));
  }
  const SynthError err = expectSynthError([&] { e["speed"] = 1; }, "e[\"speed\"]");
  EXPECT_THAT(err.message(), HasSubstr("\"speed\""));
  EXPECT_THAT(err.message(), HasSubstr("oac, spc, tmp, flt, pwr, rep"));
  EXPECT_THROW((void)c["OAC"], SynthError);
  EXPECT_THROW((void)c[""], SynthError);
}

TEST(Expressivity, Ranges) {
  EXPECT_EQ(Expressivity::range("oac"), (std::pair{0.0, 1.0}));
  for (auto name : {"spc", "tmp", "flt", "pwr", "rep"}) {
    EXPECT_EQ(Expressivity::range(name), (std::pair{-1.0, 1.0})) << name;
  }
  EXPECT_THROW(Expressivity::range("x"), SynthError);
}

TEST(Expressivity, ValidateTable) {
  struct Case {
    const char* name;
    double value;
    bool ok;
  };
  const std::vector<Case> cases = {
      {"oac", 0.0, true},   {"oac", 1.0, true},   {"oac", 0.4, true},   {"oac", -0.1, false},
      {"oac", 1.01, false}, {"oac", -1.0, false}, {"oac", kNaN, false},
  };
  std::vector<Case> all = cases;
  for (auto name : {"spc", "tmp", "flt", "pwr", "rep"}) {
    for (double v : {-1.0, -0.5, 0.0, 1.0}) all.push_back({name, v, true});
    for (double v : {-1.01, 1.5, 2.0, kNaN, std::numeric_limits<double>::infinity()}) {
      all.push_back({name, v, false});
    }
  }
  for (const Case& c : all) {
    Expressivity e;
    e[c.name] = c.value;
    if (c.ok) {
      EXPECT_NO_THROW(e.validate()) << c.name << " = " << c.value;
      continue;
    }
    const SynthError err = expectSynthError([&] { e.validate("cli"); },
                                            std::string(c.name) + " = " + std::to_string(c.value));
    const std::string range = std::string(c.name) == "oac" ? "[0, 1]" : "[-1, 1]";
    EXPECT_THAT(err.message(), HasSubstr(std::string(c.name) + " = ")) << c.value;
    EXPECT_THAT(err.message(), HasSubstr("is out of range " + range));
    EXPECT_THAT(err.what(), HasSubstr("cli: "));
  }
}

TEST(Expressivity, ValidateMessage) {
  Expressivity e;
  e.spc = 1.5;
  const SynthError spc = expectSynthError([&] { e.validate(); }, "spc = 1.5");
  EXPECT_EQ(spc.message(), "spc = 1.5 is out of range [-1, 1]");
  EXPECT_EQ(std::string(spc.what()), "expressivity: spc = 1.5 is out of range [-1, 1]");
  e.spc = 0;
  e.oac = kNaN;
  const SynthError oac = expectSynthError([&] { e.validate(""); }, "oac = nan");
  EXPECT_EQ(std::string(oac.what()), "oac = nan is out of range [0, 1]");
}

// --- presets ---------------------------------------------------------------------------------

std::vector<Preset> shipped() { return loadPresets(test_data::dataDir().presetFile()); }

TEST(Presets, ShippedFileHasTheThreeIntents) {
  const auto presets = shipped();
  std::vector<std::string> names;
  for (const auto& p : presets) {
    names.push_back(p.name);
    EXPECT_FALSE(p.description.empty()) << p.name;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"abrupt", "vigorous", "sluggish"}));
  // abrupt sets exactly tmp, flt, pwr, rep (§5.4 disregards oac and spc).
  const Preset& abrupt = presets[0];
  EXPECT_FALSE(abrupt.values[0].has_value());
  EXPECT_FALSE(abrupt.values[1].has_value());
  EXPECT_EQ(abrupt.values[2], 1.0);
  EXPECT_EQ(abrupt.values[3], -1.0);
  EXPECT_EQ(abrupt.values[4], 1.0);
  EXPECT_EQ(abrupt.values[5], -1.0);
  // vigorous and sluggish set all six and oppose each other on quantity, extent, speed, power.
  const Preset& vigorous = presets[1];
  const Preset& sluggish = presets[2];
  for (std::size_t i = 0; i < kDimensionCount; ++i) {
    ASSERT_TRUE(vigorous.values[i].has_value());
    ASSERT_TRUE(sluggish.values[i].has_value());
  }
  for (std::size_t i : {0u, 1u, 2u, 4u}) EXPECT_GT(*vigorous.values[i], *sluggish.values[i]);
}

TEST(Presets, AbruptAtFullStrength) {
  Expressivity base;
  base.oac = 0.7;
  base.spc = -0.3;
  base.tmp = 0.2;
  base.flt = 0.5;
  base.pwr = -0.4;
  base.rep = 0.1;
  for (const char* spec : {"abrupt", "abrupt:1"}) {
    const Expressivity e = applyPreset(base, shipped(), spec);
    EXPECT_EQ(e.tmp, 1.0) << spec;
    EXPECT_EQ(e.flt, -1.0);
    EXPECT_EQ(e.pwr, 1.0);
    EXPECT_EQ(e.rep, -1.0);
    EXPECT_EQ(e.oac, base.oac);  // disregarded by §5.4: left at the base
    EXPECT_EQ(e.spc, base.spc);
  }
}

TEST(Presets, StrengthInterpolatesFromTheBase) {
  Expressivity base;
  base.oac = 0.7;
  base.spc = -0.3;
  base.tmp = 0.2;
  base.flt = 0.5;
  const auto presets = shipped();
  const Expressivity half = applyPreset(base, presets, "abrupt:0.5");
  EXPECT_DOUBLE_EQ(half.tmp, (0.2 + 1.0) / 2);
  EXPECT_DOUBLE_EQ(half.flt, (0.5 - 1.0) / 2);
  EXPECT_DOUBLE_EQ(half.pwr, 0.5);
  EXPECT_DOUBLE_EQ(half.rep, -0.5);
  EXPECT_EQ(half.oac, 0.7);
  EXPECT_EQ(half.spc, -0.3);
  const Expressivity none = applyPreset(base, presets, "abrupt:0");
  for (auto name : Expressivity::kNames) EXPECT_EQ(none[name], base[name]) << name;
  // Every preset at every strength gives a valid setting.
  for (const auto& p : presets) {
    for (double s : {0.0, 0.25, 0.5, 1.0}) {
      const Expressivity e = applyPreset(base, presets, p.name + ":" + std::to_string(s));
      EXPECT_NO_THROW(e.validate());
    }
  }
}

TEST(Presets, Errors) {
  const auto presets = shipped();
  const Expressivity base;
  {
    const SynthError e = expectSynthError([&] { applyPreset(base, presets, "angry"); }, "angry");
    EXPECT_THAT(e.message(), HasSubstr("unknown preset \"angry\""));
    EXPECT_THAT(e.message(), HasSubstr("abrupt, vigorous, sluggish"));
  }
  for (const char* bad :
       {"abrupt:2", "abrupt:x", "abrupt:-0.1", "abrupt:", "abrupt:nan", "abrupt:0.5:1"}) {
    const SynthError e = expectSynthError([&] { applyPreset(base, presets, bad); }, bad);
    EXPECT_THAT(e.message(), HasSubstr("strength must be a number in [0,1]")) << bad;
  }
  EXPECT_THROW(applyPreset(base, presets, ""), SynthError);
  Expressivity invalid;
  invalid.spc = 3;
  EXPECT_THROW(applyPreset(invalid, presets, "abrupt"), SynthError);
}

// Writes `text` to a temporary preset file and returns the error loading it throws.
class PresetFile : public ::testing::Test {
 protected:
  void TearDown() override { std::filesystem::remove(path_); }
  SynthError loadError(const std::string& text) {
    std::ofstream(path_) << text;
    return expectSynthError([&] { loadPresets(path_); }, text);
  }
  std::string path_ = (std::filesystem::temp_directory_path() /
                       ("gesturelab_presets_test_" + std::to_string(::getpid()) + ".xml"))
                          .string();
};

TEST_F(PresetFile, ErrorsNameFileAndLine) {
  {
    const SynthError e = loadError("<presets>\n<preset name=\"a\"><tmp>1</tmp>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("malformed XML"));
    EXPECT_EQ(e.location().file, path_);
    EXPECT_EQ(e.location().line, 3);
  }
  {
    const SynthError e = loadError(
        "<presets>\n  <preset name=\"a\">\n    <speed>1</speed>\n  </preset>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("unknown element <speed>"));
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 5);
  }
  {
    const SynthError e =
        loadError("<presets>\n  <preset name=\"a\">\n    <spc>1.5</spc>\n  </preset>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("spc = 1.5 is out of range [-1, 1]"));
    EXPECT_EQ(e.location().line, 3);
  }
  {
    const SynthError e =
        loadError("<presets>\n  <preset name=\"a\">\n    <oac>lots</oac>\n  </preset>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("must contain a number"));
    EXPECT_EQ(e.location().line, 3);
  }
  {
    const SynthError e = loadError("<presets>\n  <preset>\n  </preset>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("name"));
    EXPECT_EQ(e.location().line, 2);
  }
  {
    const SynthError e =
        loadError("<presets>\n  <preset name=\"a\"/>\n  <preset name=\"a\"/>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("duplicate preset"));
    EXPECT_EQ(e.location().line, 3);
  }
  {
    const SynthError e = loadError("<presets>\n  <preset name=\"a\" strength=\"1\"/>\n</presets>");
    EXPECT_THAT(e.message(), HasSubstr("unknown attribute 'strength'"));
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().column, 20);
  }
  {
    const SynthError e = loadError("<preset name=\"a\"/>");
    EXPECT_THAT(e.message(), HasSubstr("<presets>"));
  }
}

// An attribute written twice on one element (pugixml keeps both; XML forbids it) is an error at
// the second one, naming it, on every element of the file.
TEST_F(PresetFile, AnAttributeWrittenTwiceIsAnError) {
  const struct {
    std::string text, attribute, element;
    int line, column;
  } cases[] = {
      {"<presets>\n  <preset name=\"a\" name=\"b\"><tmp>1</tmp></preset>\n</presets>", "name",
       "preset", 2, 20},
      {"<presets>\n  <preset name=\"a\" description=\"x\"\n          description=\"y\"/>\n"
       "</presets>",
       "description", "preset", 3, 11},
      {"<presets>\n  <preset name=\"a\">\n    <tmp x=\"1\" x=\"2\">1</tmp>\n  "
       "</preset>\n</presets>",
       "x", "tmp", 3, 16},
      {"<presets version=\"1\" version=\"1\">\n  <preset name=\"a\"/>\n</presets>", "version",
       "presets", 1, 22},
  };
  for (const auto& c : cases) {
    const SynthError e = loadError(c.text);
    EXPECT_EQ(e.location().file, path_) << c.text;
    EXPECT_EQ(e.location().line, c.line) << c.text;
    EXPECT_EQ(e.location().column, c.column) << c.text;
    EXPECT_THAT(e.message(),
                HasSubstr("duplicate attribute '" + c.attribute + "' on <" + c.element + ">"))
        << c.text;
  }
}

TEST(Presets, MissingFileNamesThePath) {
  const std::string path = "/nonexistent/presets.xml";
  const SynthError e = expectSynthError([&] { loadPresets(path); }, path);
  EXPECT_THAT(e.what(), HasSubstr(path));
}

}  // namespace
}  // namespace gesturelab::synth
