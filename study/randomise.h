// The default study of a stimulus set and each participant's randomised trial sequence: pure
// functions of the set, the participant's list and seed, so that a participant's whole sequence
// can be rebuilt from participants.seed (docs/study-runner.md, "Randomisation").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "study/definition.h"
#include "study/manifest.h"

namespace gesturelab::study {

// One forced-choice pair of a set: an utterance's neutral clip and one modified clip.
// Pairs and groups never mix expressivity models: the neutral clip is the one of the modified
// clip's model and utterance.
struct ChoicePair {
  std::string utterance, dimension, direction;  // the modified clip's change from neutral
  std::string model;                            // both clips' (SetEntry::model)
  std::string neutral, modified;                // clip ids
};

// One ranking group: an utterance's neutral clip and its strong, slight and inconsistent clips
// of one intent (formats.md section 14's roles), in that role order.
struct RankingGroup {
  std::string utterance, intent;
  std::string model;                 // every clip's
  std::array<std::string, 4> clips;  // ids, in kRankingRoles order
};
inline constexpr std::array<const char*, 4> kRankingRoles = {"neutral", "strong", "slight",
                                                             "inconsistent"};

// A study's design over a set: every (neutral, modified) pair of an utterance and every complete
// ranking group, the pairs dealt into `lists` lists. Pairs are sorted by (dimension, direction,
// model, utterance) and pair k goes to list k mod lists, so every list has each dimension's
// pairs within one of each other (and, in a set of several models, each model's pairs of a
// dimension spread over the lists rather than one model per list); every list has every
// ranking group.
//
// Practice trials never show a pair of the participant's own list (docs/study-runner.md,
// "Practice"): they are drawn from `practice_pairs` (pairs set aside for practice only: those of
// the definition's practice utterance, or, when there is one list and no practice utterance,
// `practice_trials` pairs taken out of the list, evenly spaced over the sorted pairs) together
// with the pairs of the other lists.
struct StudyDesign {
  std::vector<ChoicePair> pairs;           // the main pairs, dealt into the lists
  std::vector<ChoicePair> practice_pairs;  // shown only as practice (and attention checks)
  std::vector<RankingGroup> rankings;
  int lists = 1;
  int practice_trials = 1;   // forced-choice trials recorded as kind 'practice', first
  int attention_checks = 0;  // kind 'attention', spread through the forced-choice block
  // The blocks in the order they run: "forced_choice", "ranking" (either may be absent).
  std::vector<std::string> blocks = {"forced_choice", "ranking"};
};
inline constexpr int kMaxLists = 64;

// Builds the default design of `set` (pairs and groups in a fixed, sorted order). Throws
// StudyError naming the manifest when the set has no pair and no complete ranking group, when a
// ranking group lacks a role or has one twice, or when `lists` is outside 1..kMaxLists or
// exceeds the number of pairs.
StudyDesign defaultDesign(const StimulusSet& set, int lists);

// The design a definition asks for (definition.h). Throws StudyError naming FILE:LINE of the
// element at fault: a block with no trials in this set (no pairs, no ranking groups), more
// trials per participant than pairs, trials that do not divide the pairs into equal lists, more
// lists than pairs, a practice utterance the set lacks or with no pairs, more practice trials
// or attention checks than pairs outside a list (or forced-choice trials) allow.
StudyDesign designFromDefinition(const StimulusSet& set, const StudyDefinition& definition);

// A trial as planned for one participant (the fields of a trials row).
struct PlannedTrial {
  std::string kind;  // practice | forced_choice | attention | ranking
  std::vector<std::string> stimulus_ids;
  // forced choice and practice: the change from the first clip to the second; attention: the
  // answer the trial asks for (which is that change too).
  std::optional<std::string> correct_dimension, correct_direction, intent;
};

// The participant's sequence (practice, then the blocks in the design's order), a pure function
// of (design, list, seed):
//  - forced choice: the list's pairs; A/B order counterbalanced (within each dimension the
//    neutral-first and modified-first pairs differ by at most one, and over the whole block by
//    at most one); correct_direction is the change from the first clip to the second, so it is
//    the pair's direction when the neutral clip is first and the opposite otherwise;
//  - order: uniformly random among the orders with no two consecutive trials of the same
//    dimension, drawn step by step (see sequenceAvoidingRepeats); the ranking block likewise
//    with no two consecutive trials of the same intent;
//  - ranking positions: a Latin-square rotation of a seeded base order, so that over the
//    participant's ranking trials each role stands in each position equally often (within one);
//  - practice: `practice_trials` distinct pairs outside the participant's list (the design's
//    practice pairs and the other lists' pairs), drawn by the seed, A/B order drawn, kind
//    'practice';
//  - attention checks: the forced-choice block of n trials is cut into `attention_checks` equal
//    parts and check j goes after a seeded trial of part j (never before the first trial), so
//    they are spread and never adjacent to each other. Each shows a pair outside the list when
//    there is one (else one of the list's), in a drawn order, chosen among the candidates whose
//    dimension differs from both neighbouring forced-choice trials when such a candidate
//    exists; it asks for that pair's change (correct_dimension, correct_direction). The
//    no-repeat rule of the forced-choice trials holds with the checks removed, and with them in
//    place whenever a candidate of another dimension exists (three or more dimensions).
std::vector<PlannedTrial> planTrials(const StudyDesign& design, int list, std::uint64_t seed);

// The list a new participant gets: the least filled (fewest participants so far), the lowest
// index among equals. `filled[i]` is list i's count; its size is the number of lists.
int leastFilledList(const std::vector<int>& filled);

// Whether a session holds its list's slot at `now_ms` (docs/study-runner.md, lists): a completed
// one for good, an ended one (failed attention checks) never, any other while it was active (its
// start or last answer, `last_activity_ms`) less than `hold_ms` ago. The server's count
// (study/participants.h) and the simulation's (study/simulate.cpp) both apply it.
inline bool holdsSlot(bool completed, bool ended, std::int64_t now_ms,
                      std::int64_t last_activity_ms, std::int64_t hold_ms) {
  return completed || (!ended && now_ms - last_activity_ms < hold_ms);
}

// The random numbers: SplitMix64 (Steele, Lea & Flood 2014), the same on every platform, and an
// unbiased integer below n by rejection (Lemire 2019's bound). std:: distributions are not used
// because their output differs between standard libraries.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  std::uint64_t below(std::uint64_t n);  // uniform in [0, n), n > 0
 private:
  std::uint64_t state_;
};

// An order of `categories` (indices of the items) in which no two consecutive items share a
// category, when one exists: each step draws uniformly among the remaining items whose category
// differs from the previous one and whose removal leaves a feasible remainder (a multiset with
// largest count m and n items, following category p, can be ordered iff m <= ceil(n/2) and, when
// n is odd and m = (n+1)/2, the largest category is not p). When no such order exists at all
// (e.g. one category), a plain Fisher-Yates shuffle.
std::vector<std::size_t> sequenceAvoidingRepeats(const std::vector<std::string>& categories,
                                                 Rng& rng);

}  // namespace gesturelab::study
