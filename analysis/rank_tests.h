// Rank tests on blocks × treatments (Friedman, Kendall's W, Page's L), the Wilcoxon
// signed-rank test for paired samples, and Holm's adjustment of several p-values.
//
// Blocks × treatments data is a vector of blocks, each a vector of k scores, one per treatment
// in the same order (for a ranking study: a block is one ranking trial, a treatment one role).
// Within each block the scores are ranked ascending, 1 = the smallest, tied scores getting the
// mean of the ranks they span ("average" ranks).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace gesturelab::analysis {

// Scores: blocks[b][j] is treatment j's score in block b. All blocks have the same k.
using BlockScores = std::vector<std::vector<double>>;

// The within-block average ranks (1 = smallest) of every block, same shape as the input.
BlockScores withinBlockRanks(const BlockScores& blocks);

// Friedman's (1937) test with the tie correction, and Kendall's W from it.
struct FriedmanResult {
  std::size_t blocks;      // m
  std::size_t treatments;  // k
  // R_j / m: each treatment's mean within-block rank.
  std::vector<double> mean_ranks;
  // χ²_F = [12 / (m k (k + 1)) · Σ_j R_j² − 3 m (k + 1)] / C, with R_j the rank sum of
  // treatment j and the tie correction C = 1 − Σ_ties (t³ − t) / (m (k³ − k)) over every group
  // of t tied scores in every block (scipy's friedmanchisquare). NaN when C = 0 (every block
  // all tied).
  double statistic;
  int df;    // k − 1
  double p;  // P(χ²_{k−1} >= statistic), NaN with the statistic
  // Kendall's coefficient of concordance from the tie-corrected statistic:
  // W = χ²_F / (m (k − 1)), in [0, 1]; NaN with the statistic.
  double kendall_w;
};
// Preconditions (AnalysisError otherwise): m >= 1, k >= 2, every block of size k, no NaN.
FriedmanResult friedman(const BlockScores& blocks);

// How a p-value was obtained.
enum class PMethod { kExact, kNormal };
const char* toString(PMethod method);  // "exact", "normal"

// Page's (1963) L test for an ordered alternative.
struct PageResult {
  std::size_t blocks;      // m
  std::size_t treatments;  // k
  // L = Σ_j c_j R_j, with c_j treatment j's predicted rank (k = predicted highest scores) and
  // R_j its within-block rank sum. Ties in a block give average ranks and may make L a
  // half-integer.
  double l;
  // One-sided P(L_0 >= l) under H0 (every block's ranks a uniform random permutation).
  //   kExact: the exact null distribution — the distribution of one block's Σ_j j·π(j) over
  //     the k! permutations π, convolved m times (dynamic programming over the sum) — used when
  //     k <= kPageExactMaxTreatments, m <= kPageExactMaxBlocks, and m <=
  //     kPageExactMaxBlocksBeyondThree if k > 3 (analysis/stats_common.h). The null has integer
  //     support; a half-integer l counts from the next integer up.
  //   kNormal: 1 − Φ((L − E) / √V), E = m k (k + 1)² / 4, V = m k² (k + 1)(k² − 1) / 144
  //     (no tie correction), otherwise.
  double p;
  PMethod method;
};
// predicted_ranks[j] in 1..k, each exactly once: the rank treatment j is predicted to take
// within a block (k = largest scores). For a ranking study with appropriateness = 5 − rank and
// the prediction strong > slight > neutral > inconsistent, strong's predicted rank is 4 and
// inconsistent's 1. Preconditions: m >= 1, k >= 3, every block of size k, no NaN.
PageResult pageTrend(const BlockScores& blocks, std::span<const int> predicted_ranks);
// As above with the method forced (kExact for any m and k <= kPageExactMaxTreatments).
PageResult pageTrend(const BlockScores& blocks, std::span<const int> predicted_ranks,
                     PMethod method);

// The Wilcoxon (1945) signed-rank test of paired samples x, y (differences d = x − y),
// two-sided, H0: d symmetric about 0.
struct WilcoxonResult {
  std::size_t pairs;    // all pairs given
  std::size_t nonzero;  // n: pairs with d != 0 (zeros are dropped: Wilcoxon's zero method)
  double w_plus;        // sum of the ranks of |d| (average ranks for ties) where d > 0
  double w_minus;       // ... where d < 0; w_plus + w_minus = n (n + 1) / 2
  double statistic;     // min(w_plus, w_minus), scipy's two-sided statistic
  // kNormal only: z = (statistic − n (n + 1) / 4) / σ, σ² = n (n + 1)(2n + 1) / 24 −
  // Σ_ties (t³ − t) / 48 (no continuity correction); NaN for kExact.
  double z;
  // Two-sided p-value.
  //   kExact: 2·min(P(W+ <= w_plus), P(W+ >= w_plus)) from the exact distribution of W+ (capped
  //     at 1; exactly 1 at the centre), used when pairs <= kWilcoxonExactMaxPairs, no d is zero
  //     and no two |d| tie.
  //   kNormal: 2·(1 − Φ(|z|)) otherwise.
  // This is scipy 1.10's wilcoxon(zero_method='wilcox', correction=False, mode='auto') except
  // for tied |d| without zeros in <= 50 pairs, where scipy stays exact on truncated rank sums
  // and this test uses the tie-corrected normal approximation.
  // NaN when n = 0 (no pairs, or every difference zero).
  double p;
  PMethod method;
};
// Preconditions: x.size() == y.size(), no NaN.
WilcoxonResult wilcoxonSignedRank(std::span<const double> x, std::span<const double> y);

// Holm's (1979) step-down adjustment: with the m finite p-values sorted ascending,
// p_(1) <= … <= p_(m), adjusted p_(i) = max_{j <= i} min(1, (m − j + 1)·p_(j)); returned in the
// input's order. NaN entries stay NaN and do not count in m. Each adjusted value is >= its raw
// value, and the adjustment keeps the raw values' order. Preconditions: finite entries in [0, 1].
std::vector<double> holm(std::span<const double> p_values);

}  // namespace gesturelab::analysis
