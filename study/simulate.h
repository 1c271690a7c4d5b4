// Simulated participants: a complete study database of the paper's design (§6), answered by a
// documented observer model, for the demo, the tests and power analysis before any person has
// taken part. Without a stimulus set: the trials refer to the clip ids a built set would have
// (formats.md section 14, manifest ids UTTERANCE-neutral, UTTERANCE-DIM-DIRECTION,
// UTTERANCE-INTENT-ROLE) and the stimuli table lists them, with no files behind them.
//
// The design per participant (docs/design.md, "Simulated participants"): one practice trial; the
// forced-choice block, every dimension × both directions × kSimulatedUtterances, shuffled so
// that no two consecutive trials share a dimension, with kAttentionChecks attention checks at
// 1/3 and 2/3 of it; then the ranking block, one trial per intent (abrupt, vigorous, sluggish).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "study/store.h"

namespace gesturelab::study {

inline constexpr int kMaxSimulatedParticipants = 100000;
inline constexpr std::array<std::string_view, 2> kSimulatedUtterances = {"gurley_brown",
                                                                         "short_offer"};
inline constexpr int kAttentionChecks = 2;

// The six dimensions in the documented order; the four ranking roles; the three intents.
inline constexpr std::array<std::string_view, 6> kDimensions = {"oac", "spc", "tmp",
                                                                "flt", "pwr", "rep"};
inline constexpr std::array<std::string_view, 4> kRoles = {"neutral", "strong", "slight",
                                                           "inconsistent"};
inline constexpr std::array<std::string_view, 3> kIntents = {"abrupt", "vigorous", "sluggish"};

// How a simulated participant answers. Probabilities, each row of `confusion` sums to 1.
struct Observer {
  std::string name;
  // confusion[t][a]: P(answering dimension a | dimension t changed), kDimensions order.
  std::array<std::array<double, 6>, 6> confusion{};
  // P(direction correct | dimension correct), per true dimension; a wrong dimension's direction
  // is a fair coin.
  std::array<double, 6> direction_accuracy{};
  // Plackett-Luce worths per intent (kIntents order) and role (kRoles order), summing to 1.
  std::array<std::array<double, 4>, 3> worths{};
  double attention_pass = 1;  // P(an attention check answered as instructed)
  double incomplete = 0;      // P(a participant stops before the end)
};

// The "paper observer" (docs/design.md): calibrated to §6's published recognition rates.
const Observer& paperObserver();
// The observer named on the command line ("paper"); StudyError naming --observer otherwise.
const Observer& observerNamed(const std::string& name);

// The observer's expected recognition: one row per dimension and one "all" (every dimension has
// the same number of forced-choice trials, so "all" is the mean of the rows; its direction rate
// is P(both correct) / P(dimension correct) over the dimensions).
std::vector<ExpectationRow> expectedRecognition(const Observer& observer);
// The observer's ranking model: worths and, exactly over the 24 orders, the expected mean rank
// and share of first places per intent and role.
std::vector<RankingExpectationRow> expectedRanking(const Observer& observer);

struct SimulationOptions {
  int participants = 0;  // 1 .. kMaxSimulatedParticipants
  std::uint64_t seed = 1;
  std::string observer = "paper";
};

struct SimulationSummary {
  int participants = 0;
  int completed = 0;
  std::int64_t trials = 0;
  std::int64_t responses = 0;
};

// Writes a new study database at `db_path` (all or nothing, study::createComplete; refuses an
// existing file). Deterministic for the options: the same bytes of every table on every
// platform (the random draws are explicit, formats of numbers fixed).
SimulationSummary simulate(const std::string& db_path, const SimulationOptions& options);

}  // namespace gesturelab::study
