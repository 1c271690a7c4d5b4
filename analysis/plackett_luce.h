// Plackett–Luce worths from complete rankings, by Hunter's (2004) MM algorithm.
//
// Model (Luce 1959, Plackett 1975): items 0..K−1 with worths γ_i > 0; a ranking is made by
// choosing the first item from all K with probability γ_i / Σ γ, the second from the rest, and
// so on. A ranking ω = (ω_1, …, ω_K), most preferred first, has likelihood
//   Π_{s=1}^{K−1} γ_{ω_s} / Σ_{t >= s} γ_{ω_t}.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "analysis/stats_common.h"

namespace gesturelab::analysis {

// All K! complete orderings of K items (0 < K <= kPlackettLuceMaxItems), in lexicographic
// order; an ordering's index in this table identifies it, so that rankings are kept as a count
// per index (the participant aggregate of the bootstrap).
class Orderings {
 public:
  explicit Orderings(std::size_t items);

  std::size_t items() const { return k_; }
  std::size_t size() const { return orders_.size() / k_; }  // K!
  // Ordering number index: K item indices, most preferred first.
  std::span<const int> order(std::size_t index) const;
  // The index of a complete ordering (each of 0..K−1 once; AnalysisError otherwise).
  std::size_t indexOf(std::span<const int> order) const;

 private:
  std::size_t k_;
  std::vector<int> orders_;  // size() rows of K
};

struct PlackettLuceOptions {
  // Stop when max_i |γ_i' − γ_i| / γ_i' <= tolerance (worths normalised to sum 1).
  double tolerance = kPlackettLuceTolerance;
  int max_iterations = kPlackettLuceMaxIterations;
  // Starting worths (K positive values, normalised on entry); empty: all 1 / K. A bootstrap
  // starts each resample from the full sample's worths to save iterations.
  std::vector<double> start = {};
};

struct PlackettLuceResult {
  // γ_i, normalised to sum 1, in item order. All NaN when the MLE does not exist (below) or
  // there are no rankings.
  std::vector<double> worths;
  int iterations = 0;
  // True when the tolerance was met within max_iterations.
  bool converged = false;
  // Hunter's Assumption 1 (Ford 1957): for every split of the items into two non-empty groups,
  // some ranking puts an item of the first group above one of the second; equivalently, the
  // directed graph "i ranked above j in some ranking of positive count" is strongly connected.
  // Exactly then the maximum-likelihood worths exist and are unique (up to scale). When it
  // fails — an item always ranked first (its worth would be infinite), always last (worth 0),
  // a single ranking, or groups never compared across — no MLE exists: mle_exists = false,
  // worths NaN, converged = false, iterations = 0. No prior or ε is added.
  bool mle_exists = false;
};

// counts[o] >= 0 (any real weight: a count of participants or of resampled participants) of
// ordering o of the table; counts.size() == orderings.size() (AnalysisError otherwise).
//
// Hunter's MM update for complete rankings: with w_i the number of stages s = 1..K−1 at which
// i is chosen (weighted by the counts),
//   γ_i' = w_i / Σ_rankings count · Σ_{s=1}^{K−1} [i ∈ {ω_s..ω_K}] / Σ_{t >= s} γ_{ω_t},
// then normalised to sum 1; the log-likelihood increases at every step.
PlackettLuceResult plackettLuce(const Orderings& orderings, std::span<const double> counts,
                                const PlackettLuceOptions& options = {});

// The log-likelihood of the worths (any positive scale) for the weighted rankings.
double plackettLuceLogLikelihood(const Orderings& orderings, std::span<const double> counts,
                                 std::span<const double> worths);

}  // namespace gesturelab::analysis
