// The expansion (stimuli/expand.h): the built-in sets' counts, roles, settings and orders,
// content hashes, shared files, and the models of a set and its blocks.
#include "stimuli/expand.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "stimuli/build.h"
#include "stimuli/error.h"
#include "stimuli/set.h"
#include "stimuli/sha256.h"
#include "tests/stimuli/stimuli_fixture.h"
#include "tests/temp_dir.h"

namespace gesturelab::stimuli {
namespace {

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

}  // namespace
}  // namespace gesturelab::stimuli
