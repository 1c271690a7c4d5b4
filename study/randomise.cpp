#include "study/randomise.h"

#include <algorithm>
#include <map>
#include <tuple>

#include "study/error.h"

namespace gesturelab::study {
namespace {

std::string opposite(const std::string& direction) {
  return direction == "increase" ? "decrease" : "increase";
}

template <class T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(i)]);
}

// Whether the remaining counts (n items) can follow an item of category `prev` with no repeat.
bool feasible(const std::map<std::string, int>& counts, int n, const std::string& prev) {
  if (n == 0) return true;
  int m = 0;
  for (const auto& [c, k] : counts) m = std::max(m, k);
  if (m > (n + 1) / 2) return false;
  if (n % 2 == 1) {
    const auto it = counts.find(prev);
    if (it != counts.end() && it->second == (n + 1) / 2) return false;
  }
  return true;
}

}  // namespace

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t Rng::below(std::uint64_t n) {
  // Rejects the top partial block of 2^64 so that every residue is equally likely.
  const std::uint64_t limit = (~std::uint64_t{0}) - (~std::uint64_t{0}) % n;
  std::uint64_t x = next();
  while (x >= limit) x = next();
  return x % n;
}

std::vector<std::size_t> sequenceAvoidingRepeats(const std::vector<std::string>& categories,
                                                 Rng& rng) {
  const int n = static_cast<int>(categories.size());
  std::map<std::string, int> counts;
  for (const std::string& c : categories) ++counts[c];
  std::vector<std::size_t> order;
  if (!feasible(counts, n, "")) {
    order.resize(categories.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    shuffle(order, rng);
    return order;
  }
  std::vector<bool> used(categories.size(), false);
  std::string prev;
  for (int left = n; left > 0; --left) {
    std::vector<std::size_t> eligible;
    for (std::size_t i = 0; i < categories.size(); ++i) {
      if (used[i] || (!order.empty() && categories[i] == prev)) continue;
      --counts[categories[i]];
      if (feasible(counts, left - 1, categories[i])) eligible.push_back(i);
      ++counts[categories[i]];
    }
    // Never empty: the remainder was feasible, so some item can go next.
    const std::size_t pick = eligible[rng.below(eligible.size())];
    used[pick] = true;
    --counts[categories[pick]];
    prev = categories[pick];
    order.push_back(pick);
  }
  return order;
}

StudyDesign defaultDesign(const StimulusSet& set, int lists) {
  StudyDesign d;
  std::map<std::string, std::string> neutral;  // utterance -> neutral clip id
  for (const SetEntry& e : set.entries)
    if (!e.composite && e.role == "neutral") {
      if (neutral.count(*e.utterance) != 0)
        throw StudyError(set.manifest, "utterance '" + *e.utterance + "' has two neutral clips");
      neutral[*e.utterance] = e.id;
    }
  std::map<std::pair<std::string, std::string>, std::array<std::string, 4>> groups;
  for (const SetEntry& e : set.entries) {
    if (e.composite) continue;
    if (e.role == "modified") {
      const auto it = neutral.find(*e.utterance);
      if (it == neutral.end())
        throw StudyError(set.manifest, "clip '" + e.id + "': utterance '" + *e.utterance +
                                           "' has no neutral clip to pair it with");
      d.pairs.push_back({*e.utterance, *e.dimension, *e.direction, it->second, e.id});
    } else if (e.role != "neutral") {
      auto& g = groups[{*e.utterance, *e.intent}];
      for (std::size_t r = 1; r < 4; ++r)
        if (e.role == kRankingRoles[r]) {
          if (!g[r].empty())
            throw StudyError(set.manifest, "utterance '" + *e.utterance + "', intent '" +
                                               *e.intent + "' has two " + *e.role + " clips");
          g[r] = e.id;
        }
    }
  }
  for (auto& [key, g] : groups) {
    const auto it = neutral.find(key.first);
    if (it == neutral.end())
      throw StudyError(set.manifest,
                       "utterance '" + key.first + "' has ranking clips but no neutral clip");
    g[0] = it->second;
    for (std::size_t r = 1; r < 4; ++r)
      if (g[r].empty())
        throw StudyError(set.manifest, "utterance '" + key.first + "', intent '" + key.second +
                                           "' has no " + kRankingRoles[r] + " clip");
    d.rankings.push_back({key.first, key.second, g});
  }
  std::sort(d.pairs.begin(), d.pairs.end(), [](const ChoicePair& a, const ChoicePair& b) {
    return std::tie(a.dimension, a.direction, a.utterance) <
           std::tie(b.dimension, b.direction, b.utterance);
  });
  if (d.pairs.empty() && d.rankings.empty())
    throw StudyError(set.manifest, "no forced-choice pair and no ranking group: nothing to ask");
  if (lists < 1 || lists > kMaxLists)
    throw StudyError("--lists",
                     std::to_string(lists) + " is outside 1.." + std::to_string(kMaxLists));
  if (lists > 1 && lists > static_cast<int>(d.pairs.size()))
    throw StudyError("--lists", std::to_string(lists) + " lists but only " +
                                    std::to_string(d.pairs.size()) + " pairs");
  d.lists = lists;
  if (d.pairs.empty()) d.practice_trials = 0;
  return d;
}

int leastFilledList(const std::vector<int>& filled) {
  return static_cast<int>(std::min_element(filled.begin(), filled.end()) - filled.begin());
}

std::vector<PlannedTrial> planTrials(const StudyDesign& design, int list, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<ChoicePair> pairs;
  for (std::size_t k = 0; k < design.pairs.size(); ++k)
    if (static_cast<int>(k % design.lists) == list) pairs.push_back(design.pairs[k]);

  // A/B order: walk the pairs dimension by dimension (dimensions and pairs within each in a
  // seeded order), alternating the orientation with one running toggle.
  std::map<std::string, std::vector<std::size_t>> by_dim;
  for (std::size_t i = 0; i < pairs.size(); ++i) by_dim[pairs[i].dimension].push_back(i);
  std::vector<std::string> dims;
  for (auto& [dim, idx] : by_dim) dims.push_back(dim);
  shuffle(dims, rng);
  std::vector<bool> neutral_first(pairs.size(), false);
  bool toggle = rng.below(2) == 1;
  for (const std::string& dim : dims) {
    std::vector<std::size_t>& idx = by_dim[dim];
    shuffle(idx, rng);
    for (const std::size_t i : idx) {
      neutral_first[i] = toggle;
      toggle = !toggle;
    }
  }
  const auto choiceTrial = [&](std::size_t i, const char* kind) {
    const ChoicePair& p = pairs[i];
    PlannedTrial t;
    t.kind = kind;
    t.correct_dimension = p.dimension;
    if (neutral_first[i]) {
      t.stimulus_ids = {p.neutral, p.modified};
      t.correct_direction = p.direction;
    } else {
      t.stimulus_ids = {p.modified, p.neutral};
      t.correct_direction = opposite(p.direction);
    }
    return t;
  };

  std::vector<PlannedTrial> practice, choice, ranking;
  for (int k = 0; k < design.practice_trials && !pairs.empty(); ++k)
    practice.push_back(choiceTrial(rng.below(pairs.size()), "practice"));

  std::vector<std::string> cats;
  for (const ChoicePair& p : pairs) cats.push_back(p.dimension);
  for (const std::size_t i : sequenceAvoidingRepeats(cats, rng))
    choice.push_back(choiceTrial(i, "forced_choice"));

  // Ranking: order by intent without repeats, positions by rotation of a seeded base order:
  // trial k puts role r at position (base[r] + k + offset) mod 4.
  std::vector<std::string> intents;
  for (const RankingGroup& g : design.rankings) intents.push_back(g.intent);
  const std::vector<std::size_t> rorder = sequenceAvoidingRepeats(intents, rng);
  std::vector<std::size_t> base = {0, 1, 2, 3};
  shuffle(base, rng);
  const std::size_t offset = rng.below(4);
  for (std::size_t k = 0; k < rorder.size(); ++k) {
    const RankingGroup& g = design.rankings[rorder[k]];
    PlannedTrial t;
    t.kind = "ranking";
    t.intent = g.intent;
    t.stimulus_ids.assign(4, "");
    for (std::size_t r = 0; r < 4; ++r) t.stimulus_ids[(base[r] + k + offset) % 4] = g.clips[r];
    ranking.push_back(std::move(t));
  }

  std::vector<PlannedTrial> out = practice;
  const auto& first = design.forced_choice_first ? choice : ranking;
  const auto& second = design.forced_choice_first ? ranking : choice;
  out.insert(out.end(), first.begin(), first.end());
  out.insert(out.end(), second.begin(), second.end());
  return out;
}

}  // namespace gesturelab::study
