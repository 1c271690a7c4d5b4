// The default design of a set and the randomisation's invariants over many seeds: the trial
// sequence is a pure function of (design, list, seed); no two consecutive trials of one dimension
// (or intent); A/B order and ranking positions counterbalanced; lists filled least first.
#include "study/randomise.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "study/error.h"
#include "study/manifest.h"
#include "study/study_set.h"
#include "temp_dir.h"

namespace gesturelab::study {
namespace {

using testing::SetSpec;
using testing::TempDir;

StudyDesign designOf(const SetSpec& spec, int lists, TempDir& dir) {
  testing::writeSet(dir.path() / "set", spec);
  return defaultDesign(loadStimulusSet((dir.path() / "set").string()), lists);
}

TEST(DefaultDesign, PairsAndGroupsOfTheSet) {
  TempDir dir("gesturelab_study");
  const StudyDesign d = designOf({}, 1, dir);
  // Utterances x dimensions x directions; one list leaves no pair outside it, so the practice
  // pair is set aside.
  EXPECT_EQ(d.pairs.size(), 2u * 3 * 2 - 1);
  ASSERT_EQ(d.practice_pairs.size(), 1u);
  EXPECT_EQ(d.rankings.size(), 2u * 2);  // utterances x intents
  std::vector<ChoicePair> all = d.pairs;
  all.insert(all.end(), d.practice_pairs.begin(), d.practice_pairs.end());
  for (const ChoicePair& p : all) {
    EXPECT_EQ(p.neutral, p.utterance + "-neutral");
    EXPECT_EQ(p.modified, p.utterance + "-" + p.dimension + "-" + p.direction);
  }
  for (const RankingGroup& g : d.rankings) {
    EXPECT_EQ(g.clips[0], g.utterance + "-neutral");
    for (std::size_t r = 1; r < 4; ++r)
      EXPECT_EQ(g.clips[r], g.utterance + "-" + g.intent + "-" + kRankingRoles[r]);
  }
}

TEST(DefaultDesign, RefusesTooManyListsAndIncompleteGroups) {
  TempDir dir("gesturelab_study");
  EXPECT_THROW(designOf({}, 13, dir), StudyError);  // 12 pairs
  EXPECT_THROW(designOf({}, 0, dir), StudyError);
  // A ranking group without its inconsistent clip.
  TempDir dir2("gesturelab_study");
  testing::writeSet(dir2.path() / "set");
  auto set = loadStimulusSet((dir2.path() / "set").string());
  set.entries.erase(set.entries.begin() +
                    static_cast<long>(set.by_id.at("u1-abrupt-inconsistent")));
  try {
    defaultDesign(set, 1);
    FAIL() << "an incomplete ranking group was accepted";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("'abrupt' has no inconsistent clip"), std::string::npos)
        << e.what();
  }
}

TEST(Randomise, SameSeedSameSequenceOtherSeedOther) {
  TempDir dir("gesturelab_study");
  const StudyDesign d = designOf({}, 1, dir);
  const auto ids = [](const std::vector<PlannedTrial>& ts) {
    std::vector<std::vector<std::string>> out;
    for (const auto& t : ts) out.push_back(t.stimulus_ids);
    return out;
  };
  EXPECT_EQ(ids(planTrials(d, 0, 7)), ids(planTrials(d, 0, 7)));
  int differing = 0;
  for (std::uint64_t s = 1; s <= 20; ++s)
    differing += ids(planTrials(d, 0, s)) != ids(planTrials(d, 0, s + 100));
  EXPECT_GE(differing, 19);
}

struct Case {
  SetSpec spec;
  int lists;
  int practice = 1;
  int checks = 0;
};

class Invariants : public ::testing::TestWithParam<Case> {};

TEST_P(Invariants, OverManySeeds) {
  TempDir dir("gesturelab_study");
  StudyDesign d = designOf(GetParam().spec, GetParam().lists, dir);
  const StimulusSet set = loadStimulusSet((dir.path() / "set").string());
  if (GetParam().practice != 1 || GetParam().checks != 0) {
    StudyDefinition def = defaultDefinition(GetParam().lists, "", kDefaultRedirectUrl);
    def.practice_trials = GetParam().practice;
    def.attention_checks = GetParam().checks;
    d = designFromDefinition(set, def);
  }
  std::set<std::string> dims_of_set;
  for (const ChoicePair& p : d.pairs) dims_of_set.insert(p.dimension);
  std::map<int, std::multiset<std::string>> seen_per_list;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const int list = static_cast<int>(seed % static_cast<std::uint64_t>(d.lists));
    const std::vector<PlannedTrial> ts = planTrials(d, list, seed);
    ASSERT_FALSE(ts.empty());
    // Practice first, then the forced-choice block, then the ranking block.
    std::size_t i = 0;
    for (; i < ts.size() && ts[i].kind == "practice"; ++i) {
    }
    EXPECT_EQ(i, static_cast<std::size_t>(d.practice_trials));
    std::vector<const PlannedTrial*> fc, rk, att, block;
    const std::size_t block_start = i;
    for (; i < ts.size() && (ts[i].kind == "forced_choice" || ts[i].kind == "attention"); ++i) {
      (ts[i].kind == "attention" ? att : fc).push_back(&ts[i]);
      block.push_back(&ts[i]);
    }
    for (; i < ts.size() && ts[i].kind == "ranking"; ++i) rk.push_back(&ts[i]);
    EXPECT_EQ(i, ts.size()) << "blocks out of order, seed " << seed;
    // The list's own pairs (modified clip ids).
    std::set<std::string> own;
    for (std::size_t k = 0; k < d.pairs.size(); ++k)
      if (static_cast<int>(k % d.lists) == list) own.insert(d.pairs[k].modified);
    const auto modifiedOf = [&](const PlannedTrial& t) {
      const bool nf = set.entry(t.stimulus_ids[0]).role == "neutral";
      return set.entry(t.stimulus_ids[nf ? 1 : 0]);
    };
    // Practice: distinct pairs, none of the participant's own list, answers consistent.
    std::set<std::string> practiced;
    for (std::size_t k = 0; k < block_start; ++k) {
      const SetEntry& m = modifiedOf(ts[k]);
      EXPECT_EQ(own.count(m.id), 0u) << m.id << " practised and in the list, seed " << seed;
      EXPECT_TRUE(practiced.insert(m.id).second) << m.id << " practised twice";
      EXPECT_EQ(*ts[k].correct_dimension, *m.dimension);
    }
    // Attention checks: as many as asked, never first in the block, never adjacent, each asking
    // for the change its pair shows; no two consecutive trials of one dimension over the whole
    // block when the set has three or more dimensions.
    EXPECT_EQ(att.size(), static_cast<std::size_t>(d.attention_checks)) << "seed " << seed;
    if (!block.empty() && d.attention_checks > 0) {
      EXPECT_NE(block[0]->kind, "attention") << "seed " << seed;
    }
    for (std::size_t k = 0; k < block.size(); ++k) {
      if (block[k]->kind != "attention") continue;
      if (k > 0) {
        EXPECT_NE(block[k - 1]->kind, "attention") << "seed " << seed;
      }
      const bool nf = set.entry(block[k]->stimulus_ids[0]).role == "neutral";
      const SetEntry& m = modifiedOf(*block[k]);
      EXPECT_EQ(*block[k]->correct_dimension, *m.dimension);
      EXPECT_EQ(*block[k]->correct_direction,
                nf ? *m.direction : (*m.direction == "increase" ? "decrease" : "increase"));
      if (dims_of_set.size() >= 3 && d.lists > 1) {
        if (k > 0) {
          EXPECT_NE(*block[k]->correct_dimension, *block[k - 1]->correct_dimension)
              << "seed " << seed;
        }
        if (k + 1 < block.size()) {
          EXPECT_NE(*block[k]->correct_dimension, *block[k + 1]->correct_dimension)
              << "seed " << seed;
        }
      }
    }
    // Spread: the j-th check lies in the j-th of the equal parts of the forced-choice trials.
    std::size_t seen_fc = 0, j = 0;
    for (const PlannedTrial* t : block) {
      if (t->kind != "attention") {
        ++seen_fc;
        continue;
      }
      const std::size_t n = fc.size(), k = att.size();
      EXPECT_GE(seen_fc, 1 + j * n / k) << "seed " << seed;
      EXPECT_LT(seen_fc, 1 + (j + 1) * n / k) << "seed " << seed;
      ++j;
    }
    // The list's pairs, each exactly once.
    std::size_t expected_fc = 0;
    for (std::size_t k = 0; k < d.pairs.size(); ++k)
      expected_fc += static_cast<int>(k % d.lists) == list;
    EXPECT_EQ(fc.size(), expected_fc);
    EXPECT_EQ(rk.size(), d.rankings.size());
    std::map<std::string, int> dims;
    for (const auto* t : fc) ++dims[*t->correct_dimension];
    int most_dim = 0;
    for (const auto& [dm, n] : dims) most_dim = std::max(most_dim, n);
    const bool dims_avoidable = most_dim <= (static_cast<int>(fc.size()) + 1) / 2;
    std::set<std::string> modified;
    std::map<std::string, int> ab_balance;  // dimension -> neutral-first minus modified-first
    int total_balance = 0;
    for (std::size_t k = 0; k < fc.size(); ++k) {
      const PlannedTrial& t = *fc[k];
      ASSERT_EQ(t.stimulus_ids.size(), 2u);
      if (dims_avoidable && k > 0) {
        EXPECT_NE(*t.correct_dimension, *fc[k - 1]->correct_dimension) << "seed " << seed;
      }
      const bool neutral_first = set.entry(t.stimulus_ids[0]).role == "neutral";
      const SetEntry& mod = set.entry(t.stimulus_ids[neutral_first ? 1 : 0]);
      EXPECT_TRUE(modified.insert(mod.id).second) << mod.id << " twice";
      EXPECT_EQ(*t.correct_dimension, *mod.dimension);
      // The change from the first clip to the second.
      const std::string dir_ =
          neutral_first ? *mod.direction : (*mod.direction == "increase" ? "decrease" : "increase");
      EXPECT_EQ(*t.correct_direction, dir_);
      ab_balance[*mod.dimension] += neutral_first ? 1 : -1;
      total_balance += neutral_first ? 1 : -1;
      seen_per_list[list].insert(mod.id);
    }
    for (const auto& [dim, b] : ab_balance) EXPECT_LE(std::abs(b), 1) << dim << " seed " << seed;
    EXPECT_LE(std::abs(total_balance), 1) << "seed " << seed;
    // Ranking: no two consecutive of one intent (when the set allows it), each role in each
    // position equally often within one.
    std::map<std::string, int> intents;
    for (const auto* t : rk) ++intents[*t->intent];
    int most = 0;
    for (const auto& [in, n] : intents) most = std::max(most, n);
    const bool avoidable = most <= (static_cast<int>(rk.size()) + 1) / 2;
    std::map<std::string, std::array<int, 4>> role_pos;
    for (std::size_t k = 0; k < rk.size(); ++k) {
      if (avoidable && k > 0) {
        EXPECT_NE(*rk[k]->intent, *rk[k - 1]->intent) << "seed " << seed;
      }
      ASSERT_EQ(rk[k]->stimulus_ids.size(), 4u);
      std::set<std::string> roles;
      for (std::size_t p = 0; p < 4; ++p) {
        const SetEntry& e = set.entry(rk[k]->stimulus_ids[p]);
        EXPECT_EQ(e.utterance, set.entry(rk[k]->stimulus_ids[0]).utterance);
        if (e.role != "neutral") {
          EXPECT_EQ(*e.intent, *rk[k]->intent);
        }
        roles.insert(*e.role);
        ++role_pos[*e.role][p];
      }
      EXPECT_EQ(roles.size(), 4u);
    }
    for (const auto& [role, counts] : role_pos) {
      const auto [lo, hi] = std::minmax_element(counts.begin(), counts.end());
      EXPECT_LE(*hi - *lo, 1) << role << " seed " << seed;
    }
  }
  // Every pair is in exactly one list.
  std::set<std::string> all;
  for (const auto& [l, ids] : seen_per_list)
    for (const std::string& id : std::set<std::string>(ids.begin(), ids.end()))
      EXPECT_TRUE(all.insert(id).second) << id << " in two lists";
  EXPECT_EQ(all.size(), d.pairs.size());
}

INSTANTIATE_TEST_SUITE_P(
    Sets, Invariants,
    ::testing::Values(
        Case{{}, 1}, Case{{}, 2}, Case{{}, 3}, Case{{}, 2, 3, 2}, Case{{}, 1, 2, 3},
        Case{
            {{"a", "b", "c"}, {"oac", "spc", "tmp", "flt", "pwr", "rep"}, {"abrupt"}, 10}, 3, 2, 2},
        Case{{{"a", "b", "c"},
              {"oac", "spc", "tmp", "flt", "pwr", "rep"},
              {"abrupt", "vigorous", "sluggish"},
              10},
             1},
        Case{{{"a"}, {"spc", "tmp"}, {"abrupt"}, 10}, 1},
        Case{{{"a", "b", "c"}, {"spc"}, {"abrupt", "vigorous"}, 10}, 2}),
    [](const ::testing::TestParamInfo<Case>& info) {
      const Case& c = info.param;
      return std::to_string(c.spec.utterances.size()) + "utterances_" +
             std::to_string(c.spec.dimensions.size()) + "dimensions_" +
             std::to_string(c.spec.intents.size()) + "intents_" + std::to_string(c.lists) +
             "lists_" + std::to_string(c.practice) + "practice_" + std::to_string(c.checks) +
             "checks";
    });

TEST(SequenceAvoidingRepeats, DrawsEveryValidOrderOfASmallCase) {
  // a a b c: the valid orders (no 'a' next to 'a') of the 4 items are 12 of the 24 permutations;
  // each should be drawn about 1/12 of the time.
  const std::vector<std::string> cats = {"a", "a", "b", "c"};
  std::map<std::vector<std::size_t>, int> counts;
  Rng rng(42);
  const int draws = 24000;
  for (int k = 0; k < draws; ++k) {
    const auto order = sequenceAvoidingRepeats(cats, rng);
    for (std::size_t i = 1; i < order.size(); ++i) ASSERT_NE(cats[order[i]], cats[order[i - 1]]);
    ++counts[order];
  }
  EXPECT_EQ(counts.size(), 12u);
  // The step-wise draw is not exactly uniform over orders; every valid one stays frequent.
  for (const auto& [o, n] : counts) EXPECT_GT(n, draws / 12 / 3);
}

TEST(SequenceAvoidingRepeats, ImpossibleConstraintFallsBackToAShuffle) {
  Rng rng(1);
  const auto order = sequenceAvoidingRepeats({"a", "a", "a", "b"}, rng);
  EXPECT_EQ(std::set<std::size_t>(order.begin(), order.end()).size(), 4u);
}

TEST(LeastFilledList, FewestFirstLowestIndexOnTies) {
  EXPECT_EQ(leastFilledList({3, 1, 1, 2}), 1);
  EXPECT_EQ(leastFilledList({0, 0}), 0);
  EXPECT_EQ(leastFilledList({5, 4, 6}), 1);
}

TEST(Rng, BelowIsInRangeAndCoversIt) {
  Rng rng(9);
  std::array<int, 7> hits{};
  for (int k = 0; k < 7000; ++k) {
    const auto v = rng.below(7);
    ASSERT_LT(v, 7u);
    ++hits[v];
  }
  for (const int h : hits) EXPECT_GT(h, 800);
}

}  // namespace
}  // namespace gesturelab::study
