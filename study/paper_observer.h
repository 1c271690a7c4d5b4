// The paper observer's response model (docs/design.md, "Simulated participants: the paper
// observer"): how a simulated participant answers a forced-choice pair, an attention check and a
// ranking, and what recognition and ranking that model expects. Pure; the study it answers is
// study/simulate.h's.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "study/store.h"

namespace gesturelab::study {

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

// The observer's expected recognition over forced-choice trials of which `trials[d]` change
// dimension d (kDimensions order): one row per dimension with trials, then "all", the mean of
// the rows weighted by their trials (its direction rate is P(both correct) / P(dimension
// correct) over them). The default, equal trials, gives §6's overall 41.3% for the paper
// observer.
std::vector<ExpectationRow> expectedRecognition(const Observer& observer,
                                                const std::array<int, 6>& trials = {1, 1, 1, 1, 1,
                                                                                    1});
// The observer's ranking model: worths and, exactly over the 24 orders, the expected mean rank
// and share of first places per role, for each intent that `intents` marks (kIntents order).
std::vector<RankingExpectationRow> expectedRanking(const Observer& observer,
                                                   const std::array<bool, 3>& intents = {true, true,
                                                                                         true});

}  // namespace gesturelab::study
