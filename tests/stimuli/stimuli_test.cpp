// The stimulus module without rendering: the set format (every bad case names its line), the
// built-in sets' expansion (counts, roles, settings, orders), content hashes, shards, the
// manifest's round trip and SHA-256.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "stimuli/build.h"
#include "stimuli/error.h"
#include "stimuli/expand.h"
#include "stimuli/manifest.h"
#include "stimuli/set.h"
#include "stimuli/sha256.h"
#include "tests/temp_dir.h"
#include "tests/test_data.h"

namespace gesturelab::stimuli {
namespace {

const std::string kVersion = "gesturelab test";

std::string dataRoot() { return test_data::dataDir().root(); }

struct Loaded {
  StimulusSet set;
  Inputs inputs;
  Expansion x;
};

Loaded load(const std::string& path) {
  Loaded l;
  l.set = loadStimulusSet(path);
  l.inputs = loadInputs(l.set, dataRoot(), kVersion);
  l.x = expandSet(l.set, l.inputs);
  return l;
}

Loaded builtin(const std::string& name) { return load(dataRoot() + "/sets/" + name + ".xml"); }

// A set file text with the usual header and `body` inside <stimulus-set>.
std::string setText(const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<stimulus-set name=\"t\">\n"
         "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
         body + "</stimulus-set>\n";
}

const std::string kSingle =
    "  <single-parameter>\n    <dimension name=\"spc\" increase=\"1\" decrease=\"-1\"/>\n"
    "  </single-parameter>\n";

TEST(Sha256, KnownVectors) {
  // FIPS 180-4 examples.
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  testing::TempDir dir("gesturelab_stimuli");
  std::ofstream(dir.file("f")) << "abc";
  EXPECT_EQ(sha256File(dir.file("f")), sha256Hex("abc"));
  EXPECT_THROW(sha256File(dir.file("missing")), StimuliError);
}

// The paper's first test: 6 dimensions x 2 directions against neutral, both orders, 3 utterances.
TEST(BuiltinSets, PaperTest1ExpansionCountsAndRoles) {
  const Loaded l = builtin("paper-test1");
  const Expansion& x = l.x;
  ASSERT_EQ(l.set.utterances.size(), 3u);
  EXPECT_TRUE(std::any_of(l.set.utterances.begin(), l.set.utterances.end(),
                          [](const UtteranceSpec& u) { return u.id == "gurley_brown"; }));
  EXPECT_EQ(x.clips.size(), 3u * (1 + 6 * 2));
  EXPECT_EQ(x.pairs.size(), 3u * 6 * 2 * 2);
  EXPECT_EQ(x.composites.size(), x.pairs.size());
  EXPECT_TRUE(x.rankings.empty());
  std::map<std::string, int> roles;
  for (const ClipJob& c : x.clips) ++roles[c.role];
  EXPECT_EQ(roles["neutral"], 3);
  EXPECT_EQ(roles["modified"], 36);
  for (const ClipJob& c : x.clips) {
    const ClipJob& n = x.clip(c.utterance + "-neutral");
    EXPECT_EQ(n.expressivity.oac, 0.5);  // oac's neutral
    if (c.role != "modified") continue;
    // Exactly one dimension differs from neutral, in the named direction, to its end value.
    int changed = 0;
    for (std::string_view d : synth::Expressivity::kNames) {
      if (c.expressivity[d] == n.expressivity[d]) continue;
      ++changed;
      EXPECT_EQ(d, *c.dimension) << c.id;
      const bool up = c.expressivity[d] > n.expressivity[d];
      EXPECT_EQ(up ? "increase" : "decrease", *c.direction) << c.id;
      const double end = d == "oac" ? (up ? 1.0 : 0.2) : (up ? 1.0 : -1.0);
      EXPECT_EQ(c.expressivity[d], end) << c.id;
    }
    EXPECT_EQ(changed, 1) << c.id;
  }
  // Each (utterance, dimension, direction) in both orders; A/B members and composite agree.
  std::map<std::string, std::set<std::string>> orders;
  for (const PairJob& p : x.pairs) {
    orders[p.utterance + p.dimension + p.direction].insert(p.order);
    const ClipJob& a = x.clip(p.members[0]);
    const ClipJob& b = x.clip(p.members[1]);
    EXPECT_EQ(p.order == "neutral-first" ? a.role : b.role, "neutral") << p.id;
    EXPECT_EQ(p.order == "neutral-first" ? b.role : a.role, "modified") << p.id;
    ASSERT_TRUE(p.composite.has_value());
    const CompositeJob& c =
        *std::find_if(x.composites.begin(), x.composites.end(),
                      [&](const CompositeJob& k) { return k.id == *p.composite; });
    EXPECT_EQ(c.members, (std::vector<std::string>{p.members[0], p.members[1]}));
    EXPECT_EQ(c.kind, "paired");
    EXPECT_EQ(c.layout, "side_by_side");
  }
  EXPECT_EQ(orders.size(), 36u);
  for (const auto& [key, o] : orders) EXPECT_EQ(o.size(), 2u) << key;
  EXPECT_EQ(x.clip("gurley_brown-spc-increase").id, "gurley_brown-spc-increase");
  EXPECT_EQ(x.pairs.front().id.rfind("pair-", 0), 0u);
}

// The paper's second test: abrupt, vigorous, sluggish; neutral, strong, slight, inconsistent;
// positions from a 4x4 Latin square.
TEST(BuiltinSets, PaperTest2ExpansionCountsRolesAndLatinSquare) {
  const Loaded l = builtin("paper-test2");
  const Expansion& x = l.x;
  EXPECT_EQ(x.clips.size(), 3u * (1 + 3 * 3));
  EXPECT_EQ(x.rankings.size(), 3u * 3 * 4);
  EXPECT_EQ(x.composites.size(), x.rankings.size());
  EXPECT_TRUE(x.pairs.empty());
  std::map<std::string, std::vector<const RankingJob*>> groups;  // utterance + intent
  for (const RankingJob& r : x.rankings) groups[r.utterance + "/" + r.intent].push_back(&r);
  EXPECT_EQ(groups.size(), 9u);
  for (const auto& [key, rows] : groups) {
    ASSERT_EQ(rows.size(), 4u) << key;
    for (std::size_t pos = 0; pos < 4; ++pos) {
      std::set<std::string> column;
      for (const RankingJob* r : rows) column.insert(r->conditions[pos]);
      EXPECT_EQ(column.size(), 4u) << key << " position " << pos + 1;
    }
  }
  for (const RankingJob& r : x.rankings) {
    std::set<std::string> conditions(r.conditions.begin(), r.conditions.end());
    EXPECT_EQ(conditions, (std::set<std::string>{"neutral", "strong", "slight", "inconsistent"}));
    const synth::Expressivity neutral = x.clip(r.utterance + "-neutral").expressivity;
    for (std::size_t pos = 0; pos < 4; ++pos) {
      const ClipJob& c = x.clip(r.members[pos]);
      EXPECT_EQ(c.role, r.conditions[pos]);
      EXPECT_EQ(c.utterance, r.utterance);
      if (c.role == "neutral") continue;
      EXPECT_EQ(*c.intent, r.intent);
      if (c.role == "inconsistent") {
        // Differs from the strong variant in at least two dimensions (its manner contradicts).
        const synth::Expressivity strong =
            x.clip(r.utterance + "-" + r.intent + "-strong").expressivity;
        int differ = 0;
        for (std::string_view d : synth::Expressivity::kNames)
          differ += c.expressivity[d] != strong[d];
        EXPECT_GE(differ, 2) << c.id;
        continue;
      }
      const double strength = c.role == "strong" ? 1.0 : 0.5;
      const synth::Expressivity want = synth::applyPreset(
          neutral, l.inputs.presets, r.intent + ":" + (strength == 1.0 ? "1" : "0.5"));
      for (std::string_view d : synth::Expressivity::kNames)
        EXPECT_EQ(c.expressivity[d], want[d]) << c.id << " " << d;
    }
  }
  // The documented inconsistent settings.
  EXPECT_EQ(x.clip("gurley_brown-abrupt-inconsistent").expressivity.flt, 1.0);
  EXPECT_EQ(x.clip("gurley_brown-abrupt-inconsistent").expressivity.tmp, 1.0);
  EXPECT_EQ(x.clip("weekend-sluggish-inconsistent").expressivity.tmp, 0.8);
  EXPECT_EQ(x.clip("small_box-vigorous-inconsistent").expressivity.pwr, -0.8);
}

// paper.xml is exactly the union of the two tests (same ids, same hashes).
TEST(BuiltinSets, PaperIsTheUnionOfBothTests) {
  const Loaded both = builtin("paper");
  std::map<std::string, std::string> want, got;
  for (const char* name : {"paper-test1", "paper-test2"}) {
    const Loaded l = builtin(name);
    for (const ClipJob& c : l.x.clips) want[c.id] = c.input_hash;
    for (const CompositeJob& c : l.x.composites) want[c.id] = c.input_hash;
  }
  for (const ClipJob& c : both.x.clips) got[c.id] = c.input_hash;
  for (const CompositeJob& c : both.x.composites) got[c.id] = c.input_hash;
  EXPECT_EQ(got, want);
  EXPECT_EQ(both.x.clips.size(), 66u);
  EXPECT_EQ(both.x.composites.size(), 108u);
}

// Every input that matters changes the clip hash; nothing else does.
TEST(ContentHash, ChangesWithEveryInput) {
  Loaded l = builtin("paper-test1");
  const synth::Expressivity e = l.x.clip("weekend-neutral").expressivity;
  const std::string base = clipHashText(l.inputs, l.set, "weekend", e);
  EXPECT_EQ(base, clipHashText(l.inputs, l.set, "weekend", e));  // deterministic
  std::vector<std::pair<std::string, std::string>> variants;
  for (std::string_view d : synth::Expressivity::kNames) {
    synth::Expressivity f = e;
    f[d] = d == "oac" ? 0.6 : 0.25;
    variants.emplace_back(std::string(d), clipHashText(l.inputs, l.set, "weekend", f));
  }
  variants.emplace_back("utterance", clipHashText(l.inputs, l.set, "small_box", e));
  auto with = [&](auto change) {
    Loaded m = l;
    change(m);
    return clipHashText(m.inputs, m.set, "weekend", e);
  };
  variants.emplace_back("utterance bytes",
                        with([](Loaded& m) { m.inputs.utterances[1].sha256 = sha256Hex("x"); }));
  variants.emplace_back("agent", with([](Loaded& m) { m.inputs.agent_sha256 = sha256Hex("x"); }));
  variants.emplace_back("presets",
                        with([](Loaded& m) { m.inputs.presets_sha256 = sha256Hex("x"); }));
  variants.emplace_back("lexicon file",
                        with([](Loaded& m) { m.inputs.lexicon_files[0].second = sha256Hex("x"); }));
  variants.emplace_back("version", with([](Loaded& m) { m.inputs.program_version = "other"; }));
  variants.emplace_back("size", with([](Loaded& m) { m.set.video.width = 480; }));
  variants.emplace_back("fps", with([](Loaded& m) { m.set.video.fps = 30; }));
  variants.emplace_back("crf", with([](Loaded& m) { m.set.video.crf = 20; }));
  variants.emplace_back("preset", with([](Loaded& m) { m.set.video.x264_preset = "fast"; }));
  variants.emplace_back("samples", with([](Loaded& m) { m.set.video.samples = 0; }));
  variants.emplace_back("seed", with([](Loaded& m) { m.set.seed = 2; }));
  // The model: written only when it is not the agent profile's (whose bytes are hashed).
  const synth::Model other = l.inputs.agent.model == synth::Model::Paper2005
                                 ? synth::Model::GestureLab
                                 : synth::Model::Paper2005;
  variants.emplace_back("model", clipHashText(l.inputs, l.set, "weekend", e, other));
  EXPECT_EQ(clipHashText(l.inputs, l.set, "weekend", e, l.inputs.agent.model), base);
  std::set<std::string> seen{sha256Hex(base)};
  for (const auto& [what, text] : variants) {
    EXPECT_NE(text, base) << what;
    EXPECT_TRUE(seen.insert(sha256Hex(text)).second) << what << " collides";
  }
  // The set's name is not an input of a clip.
  EXPECT_EQ(with([](Loaded& m) { m.set.name = "other"; }), base);
}

// Identical settings are built once: the first id owns the file, the other shares its path.
TEST(Expansion, IdenticalSettingsShareOneFile) {
  testing::TempDir dir("gesturelab_stimuli");
  std::ofstream(dir.file("s.xml")) << setText(kSingle +
                                              "  <combined>\n    <intent name=\"abrupt\">\n"
                                              "      <inconsistent spc=\"1\"/>\n    </intent>\n"
                                              "  </combined>\n");
  const Loaded l = load(dir.file("s.xml"));
  const ClipJob& a = l.x.clip("fig2-abrupt-inconsistent");
  const ClipJob& b = l.x.clip("fig2-spc-increase");
  EXPECT_EQ(a.input_hash, b.input_hash);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.path, "clips/fig2-abrupt-inconsistent.mp4");  // the first id in sorted order
  EXPECT_TRUE(a.primary);
  EXPECT_FALSE(b.primary);
  EXPECT_NE(l.x.clip("fig2-spc-decrease").path, a.path);
}

struct BadCase {
  std::string name, text;
  int line;
  std::string message;
};

// Every bad set file fails with file:line and names what is wrong; none expands.
TEST(SetFormat, BadFilesNameTheirLine) {
  const std::vector<BadCase> cases = {
      {"malformed", "<stimulus-set name=\"t\">\n<utterance file=\"x\">\n</stimulus-set>\n", 3,
       "malformed XML"},
      {"unknown dimension",
       setText("  <single-parameter>\n    <dimension name=\"speed\" increase=\"1\"/>\n"
               "  </single-parameter>\n"),
       5, "unknown dimension 'speed'"},
      {"out of range",
       setText("  <single-parameter>\n    <dimension name=\"spc\" increase=\"1.5\"/>\n"
               "  </single-parameter>\n"),
       5, "spc = 1.5 is out of range [-1, 1]"},
      {"neutral out of range", setText("  <neutral oac=\"2\"/>\n" + kSingle), 4,
       "oac = 2 is out of range [0, 1]"},
      {"wrong direction",
       setText("  <neutral spc=\"0.5\"/>\n  <single-parameter>\n"
               "    <dimension name=\"spc\" increase=\"0.2\"/>\n  </single-parameter>\n"),
       6, "increase value 0.2 is not above the neutral spc 0.5"},
      {"duplicate utterance",
       setText("  <utterance file=\"data:utterances/fig2.apml\"/>\n" + kSingle), 4,
       "duplicate utterance id 'fig2' (first at line 3)"},
      {"duplicate dimension",
       setText("  <single-parameter>\n    <dimension name=\"spc\" increase=\"1\"/>\n"
               "    <dimension name=\"spc\" decrease=\"-1\"/>\n  </single-parameter>\n"),
       6, "duplicate dimension 'spc' (first at line 5)"},
      {"duplicate intent",
       setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "  </combined>\n"),
       6, "duplicate intent 'abrupt'"},
      {"unknown element", setText("  <camrea view=\"front\"/>\n" + kSingle), 4,
       "unknown element <camrea>"},
      {"unknown attribute", setText("  <video width=\"320\" hieght=\"240\"/>\n" + kSingle), 4,
       "unknown attribute 'hieght'"},
      {"odd size", setText("  <video width=\"321\"/>\n" + kSingle), 4, "width must be even"},
      {"unknown x264 preset", setText("  <video x264-preset=\"quick\"/>\n" + kSingle), 4,
       "unknown x264 preset 'quick'"},
      {"bad layout",
       setText("  <single-parameter layout=\"stacked\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n"
               "  </single-parameter>\n"),
       4, "unknown pair layout 'stacked'"},
      {"not a latin square",
       setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "    <orders>\n      <order positions=\"1 2 3 4\"/>\n"
               "      <order positions=\"1 2 3 4\"/>\n      <order positions=\"3 4 1 2\"/>\n"
               "      <order positions=\"4 3 2 1\"/>\n    </orders>\n  </combined>\n"),
       6, "not a Latin square"},
      {"no inconsistent setting",
       setText("  <combined>\n    <intent name=\"abrupt\"/>\n  </combined>\n"), 5,
       "needs an <inconsistent> setting"},
      {"unknown utterance in a block",
       setText("  <single-parameter utterances=\"nope\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n  </single-parameter>\n"),
       4, "names the utterance 'nope'"},
      {"no block", setText(""), 2, "neither <single-parameter> nor <combined>"},
      {"unknown model on the set",
       "<stimulus-set name=\"t\"\n    model=\"paper2005 greta\">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       2, "<stimulus-set> model: unknown expressivity model \"greta\""},
      {"model twice",
       "<stimulus-set name=\"t\" model=\"gesturelab gesturelab\">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       1, "model 'gesturelab' is listed twice"},
      {"no model named",
       "<stimulus-set name=\"t\" model=\" \">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       1, "'model' names no model"},
      {"unknown model on a block",
       setText("  <single-parameter model=\"paper\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n  </single-parameter>\n"),
       4, "<single-parameter> model: unknown expressivity model \"paper\""},
      {"unknown model on combined",
       setText("  <combined\n    model=\"GestureLab\">\n"
               "    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "  </combined>\n"),
       5, "<combined> model: unknown expressivity model \"GestureLab\""},
  };
  for (const BadCase& c : cases) {
    try {
      parseStimulusSet(c.text, "bad.xml");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const StimuliError& e) {
      EXPECT_EQ(e.subject(), "bad.xml") << c.name;
      EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.name << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("bad.xml:" + std::to_string(c.line) + ": ", 0), 0u)
          << e.what();
    }
  }
}

// An attribute written twice on one element (pugixml keeps both; XML forbids it) is an error
// naming the file, the line of the second one and the attribute, on every element of the format.
TEST(SetFormat, AnAttributeWrittenTwiceIsAnError) {
  const struct {
    std::string text, attribute, element;
    int line;
  } cases[] = {
      {"<stimulus-set name=\"t\"\n              name=\"u\">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       "name", "stimulus-set", 2},
      {"<stimulus-set name=\"t\">\n  <utterance file=\"data:utterances/fig2.apml\"\n"
       "             file=\"data:utterances/fig3.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       "file", "utterance", 3},
      {setText("  <video width=\"320\" width=\"640\"/>\n" + kSingle), "width", "video", 4},
      {setText("  <neutral spc=\"0\" spc=\"0.5\"/>\n" + kSingle), "spc", "neutral", 4},
      {setText("  <single-parameter>\n    <dimension name=\"spc\" increase=\"1\" "
               "increase=\"0.5\"/>\n  </single-parameter>\n"),
       "increase", "dimension", 5},
      {setText("  <single-parameter layout=\"sequential\" layout=\"side-by-side\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n  </single-parameter>\n"),
       "layout", "single-parameter", 4},
      {setText("  <combined>\n    <intent name=\"abrupt\" name=\"vigorous\">"
               "<inconsistent tmp=\"-1\"/></intent>\n  </combined>\n"),
       "name", "intent", 5},
      {setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\" "
               "tmp=\"1\"/></intent>\n  </combined>\n"),
       "tmp", "inconsistent", 5},
      {setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "    <orders>\n      <order positions=\"1 2 3 4\" positions=\"2 1 4 3\"/>\n"
               "      <order positions=\"2 1 4 3\"/>\n      <order positions=\"3 4 1 2\"/>\n"
               "      <order positions=\"4 3 2 1\"/>\n    </orders>\n  </combined>\n"),
       "positions", "order", 7},
  };
  for (const auto& c : cases) {
    try {
      parseStimulusSet(c.text, "bad.xml");
      ADD_FAILURE() << c.attribute << " twice on <" << c.element << ">: no error";
    } catch (const StimuliError& e) {
      EXPECT_EQ(e.subject(), "bad.xml") << c.text;
      EXPECT_EQ(e.line(), c.line) << c.text << e.what();
      EXPECT_NE(
          e.message().find("duplicate attribute '" + c.attribute + "' on <" + c.element + ">"),
          std::string::npos)
          << e.what();
    }
  }
}

// Errors found when the named files are read or the settings resolved: still file:line.
TEST(SetFormat, MissingFilesAndUnknownIntentsNameTheirLine) {
  testing::TempDir dir("gesturelab_stimuli");
  const std::string path = dir.file("s.xml");
  std::ofstream(path) << "<stimulus-set name=\"t\">\n  <utterance file=\"nowhere.apml\"/>\n" +
                             kSingle + "</stimulus-set>\n";
  const StimulusSet set = loadStimulusSet(path);
  try {
    loadInputs(set, dataRoot(), kVersion);
    ADD_FAILURE() << "no error for a missing utterance";
  } catch (const StimuliError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.apml"), std::string::npos) << e.what();
  }
  std::ofstream(path) << setText(
      "  <combined>\n    <intent name=\"dreamy\">\n"
      "      <inconsistent tmp=\"1\"/>\n    </intent>\n"
      "  </combined>\n");
  const StimulusSet set2 = loadStimulusSet(path);
  const Inputs in = loadInputs(set2, dataRoot(), kVersion);
  try {
    expandSet(set2, in);
    ADD_FAILURE() << "no error for an unknown intent";
  } catch (const StimuliError& e) {
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_NE(std::string(e.what()).find("dreamy"), std::string::npos) << e.what();
  }
}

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

// paper-models: paper-test1 under both models, ids MODEL-..., pairs within one model.
TEST(BuiltinSets, PaperModelsIsTest1UnderBothModels) {
  const Loaded both = builtin("paper-models");
  const Loaded one = builtin("paper-test1");
  const Expansion& x = both.x;
  EXPECT_EQ(x.models, (std::vector{synth::Model::Paper2005, synth::Model::GestureLab}));
  EXPECT_TRUE(x.model_in_ids);
  ASSERT_EQ(x.clips.size(), 2 * one.x.clips.size());
  ASSERT_EQ(x.pairs.size(), 2 * one.x.pairs.size());
  ASSERT_EQ(x.composites.size(), 2 * one.x.composites.size());
  std::map<synth::Model, int> pairs;
  for (const PairJob& p : x.pairs) {
    ++pairs[p.model];
    for (const std::string& m : p.members) EXPECT_EQ(x.clip(m).model, p.model) << p.id;
    EXPECT_EQ(p.id.rfind("pair-" + std::string(synth::toString(p.model)) + "-", 0), 0u) << p.id;
    EXPECT_EQ(p.composite, p.id);
  }
  EXPECT_EQ(pairs[synth::Model::Paper2005], 72);
  EXPECT_EQ(pairs[synth::Model::GestureLab], 72);
  for (const CompositeJob& c : x.composites)
    for (const std::string& m : c.members) EXPECT_EQ(x.clip(m).model, c.model) << c.id;
  // Every clip of paper-test1 twice, MODEL-prefixed, with the same setting; the two models'
  // hashes differ, and the agent's own model hashes as the set without a model attribute does.
  const synth::Model agent = both.inputs.agent.model;
  for (const ClipJob& c : one.x.clips) {
    const ClipJob& p = x.clip("paper2005-" + c.id);
    const ClipJob& g = x.clip("gesturelab-" + c.id);
    EXPECT_EQ(p.model, synth::Model::Paper2005);
    EXPECT_EQ(g.model, synth::Model::GestureLab);
    for (std::string_view d : synth::Expressivity::kNames) {
      EXPECT_EQ(p.expressivity[d], c.expressivity[d]) << c.id;
      EXPECT_EQ(g.expressivity[d], c.expressivity[d]) << c.id;
    }
    EXPECT_NE(p.input_hash, g.input_hash) << c.id;
    EXPECT_EQ((agent == synth::Model::Paper2005 ? p : g).input_hash, c.input_hash) << c.id;
    EXPECT_TRUE(p.primary && g.primary) << c.id;
  }
  const PairJob* pair = nullptr;
  for (const PairJob& p : x.pairs)
    if (p.id == "pair-paper2005-gurley_brown-neutral-spc-increase") pair = &p;
  ASSERT_NE(pair, nullptr);
  EXPECT_EQ(pair->members[0], "paper2005-gurley_brown-neutral");
  EXPECT_EQ(pair->members[1], "paper2005-gurley_brown-spc-increase");
  EXPECT_NE(expansionHash(x), expansionHash(one.x));
}

// A one-model set keeps the plain ids; the model is the agent's unless the set names one.
TEST(Expansion, ModelsOfSetAndBlocks) {
  const Loaded plain = builtin("paper-test1");
  EXPECT_EQ(plain.x.models, std::vector{plain.inputs.agent.model});
  EXPECT_FALSE(plain.x.model_in_ids);
  for (const ClipJob& c : plain.x.clips) EXPECT_EQ(c.model, plain.inputs.agent.model);
  EXPECT_NO_THROW(plain.x.clip("gurley_brown-neutral"));

  testing::TempDir dir("gesturelab_stimuli");
  const auto write = [&](const std::string& root_attr, const std::string& body) {
    std::ofstream(dir.file("s.xml"))
        << "<stimulus-set name=\"t\"" + root_attr +
               ">\n  <utterance file=\"data:utterances/fig2.apml\"/>\n" + body +
               "</stimulus-set>\n";
    return load(dir.file("s.xml"));
  };
  // One model named: plain ids, every clip made with it.
  const Loaded paper = write(" model=\"paper2005\"", kSingle);
  EXPECT_EQ(paper.x.models, std::vector{synth::Model::Paper2005});
  EXPECT_EQ(paper.x.clip("fig2-neutral").model, synth::Model::Paper2005);
  EXPECT_EQ(paper.x.pairs.front().model, synth::Model::Paper2005);
  // Blocks override the set; two models between the blocks put the model into every id.
  const std::string combined =
      "  <combined model=\"gesturelab\">\n    <intent name=\"abrupt\">\n"
      "      <inconsistent spc=\"1\"/>\n    </intent>\n  </combined>\n";
  const Loaded mixed = write(" model=\"paper2005\"", kSingle + combined);
  EXPECT_EQ(mixed.x.models, (std::vector{synth::Model::Paper2005, synth::Model::GestureLab}));
  EXPECT_EQ(mixed.x.clip("paper2005-fig2-spc-increase").model, synth::Model::Paper2005);
  EXPECT_EQ(mixed.x.clip("gesturelab-fig2-abrupt-strong").model, synth::Model::GestureLab);
  EXPECT_EQ(mixed.x.clip("paper2005-fig2-neutral").model, synth::Model::Paper2005);
  EXPECT_EQ(mixed.x.clip("gesturelab-fig2-neutral").model, synth::Model::GestureLab);
  for (const PairJob& p : mixed.x.pairs) EXPECT_EQ(p.model, synth::Model::Paper2005) << p.id;
  for (const RankingJob& r : mixed.x.rankings) {
    EXPECT_EQ(r.model, synth::Model::GestureLab) << r.id;
    EXPECT_EQ(r.id.rfind("rank-gesturelab-fig2-abrupt-", 0), 0u) << r.id;
    for (const std::string& m : r.members) EXPECT_EQ(mixed.x.clip(m).model, r.model) << r.id;
  }
  // The gesturelab inconsistent clip (spc 1) and the paper2005 spc increase share no file.
  EXPECT_NE(mixed.x.clip("gesturelab-fig2-abrupt-inconsistent").input_hash,
            mixed.x.clip("paper2005-fig2-spc-increase").input_hash);
  // A block with both models against a set of one.
  const Loaded block = write("",
                             "  <single-parameter model=\"gesturelab paper2005\">\n"
                             "    <dimension name=\"spc\" increase=\"1\"/>\n"
                             "  </single-parameter>\n");
  EXPECT_EQ(block.x.models, (std::vector{synth::Model::Paper2005, synth::Model::GestureLab}));
  EXPECT_EQ(block.x.pairs.size(), 4u);
  EXPECT_EQ(block.x.pairs.front().id, "pair-gesturelab-fig2-neutral-spc-increase");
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
