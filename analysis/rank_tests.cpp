#include "analysis/rank_tests.h"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "analysis/error.h"
#include "analysis/stats_common.h"

namespace gesturelab::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Average ranks (1 = smallest) of values into ranks; returns Σ (t³ − t) over the tie groups.
double averageRanks(std::span<const double> values, std::span<double> ranks) {
  const std::size_t n = values.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  double ties = 0.0;
  for (std::size_t start = 0; start < n;) {
    std::size_t end = start + 1;
    while (end < n && values[order[end]] == values[order[start]]) ++end;
    // Positions start..end−1 hold ranks start+1..end; their mean is (start + 1 + end) / 2.
    const double rank = 0.5 * static_cast<double>(start + 1 + end);
    for (std::size_t i = start; i < end; ++i) ranks[order[i]] = rank;
    const double t = static_cast<double>(end - start);
    ties += t * t * t - t;
    start = end;
  }
  return ties;
}

void checkBlocks(const char* function, const BlockScores& blocks, std::size_t min_k) {
  if (blocks.empty()) throw AnalysisError(function, "needs at least one block");
  const std::size_t k = blocks.front().size();
  if (k < min_k)
    throw AnalysisError(function, "needs at least " + std::to_string(min_k) + " treatments, got " +
                                      std::to_string(k));
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    if (blocks[b].size() != k)
      throw AnalysisError(function, "block " + std::to_string(b) + " has " +
                                        std::to_string(blocks[b].size()) + " scores, block 0 has " +
                                        std::to_string(k));
    for (double v : blocks[b])
      if (std::isnan(v))
        throw AnalysisError(function, "block " + std::to_string(b) + " holds a NaN score");
  }
}

// Rank sums R_j over the blocks, and Σ (t³ − t) over all tie groups.
std::vector<double> rankSums(const BlockScores& blocks, double* ties) {
  const std::size_t k = blocks.front().size();
  std::vector<double> sums(k, 0.0), ranks(k);
  double t = 0.0;
  for (const std::vector<double>& block : blocks) {
    t += averageRanks(block, ranks);
    for (std::size_t j = 0; j < k; ++j) sums[j] += ranks[j];
  }
  if (ties != nullptr) *ties = t;
  return sums;
}

double normalUpperTail(double z) {
  return boost::math::cdf(boost::math::complement(boost::math::normal(), z));
}

double chiSquareUpperTail(double x, double df) {
  return boost::math::cdf(boost::math::complement(boost::math::chi_squared(df), x));
}

// P(L_0 >= l) from the exact null distribution of Page's L for m blocks of k treatments
// (Page 1963): one block's L = Σ_j j·π(j) over the k! equally likely permutations π,
// convolved m times.
double pageExactUpperTail(double l, std::size_t m, std::size_t k) {
  const long a = static_cast<long>(k * (k + 1) * (k + 2) / 6);      // smallest one-block L
  const long b = static_cast<long>(k * (k + 1) * (2 * k + 1) / 6);  // largest
  std::vector<double> one(static_cast<std::size_t>(b - a + 1), 0.0);
  std::vector<int> perm(k);
  std::iota(perm.begin(), perm.end(), 1);
  double permutations = 0.0;
  do {
    long sum = 0;
    for (std::size_t j = 0; j < k; ++j) sum += static_cast<long>(j + 1) * perm[j];
    one[static_cast<std::size_t>(sum - a)] += 1.0;
    permutations += 1.0;
  } while (std::next_permutation(perm.begin(), perm.end()));
  for (double& p : one) p /= permutations;
  // dist[x] = P(L_0 = m_so_far·a + x).
  std::vector<double> dist = one;
  for (std::size_t block = 1; block < m; ++block) {
    std::vector<double> next(dist.size() + one.size() - 1, 0.0);
    for (std::size_t x = 0; x < dist.size(); ++x)
      for (std::size_t y = 0; y < one.size(); ++y) next[x + y] += dist[x] * one[y];
    dist = std::move(next);
  }
  const double from = std::ceil(l) - static_cast<double>(m) * static_cast<double>(a);
  if (from <= 0.0) return 1.0;
  double p = 0.0;
  for (std::size_t x = static_cast<std::size_t>(from); x < dist.size(); ++x) p += dist[x];
  return std::min(p, 1.0);
}

bool pageUsesExact(std::size_t m, std::size_t k) {
  return k <= kPageExactMaxTreatments && m <= kPageExactMaxBlocks &&
         (k <= 3 || m <= kPageExactMaxBlocksBeyondThree);
}

}  // namespace

const char* toString(PMethod method) { return method == PMethod::kExact ? "exact" : "normal"; }

BlockScores withinBlockRanks(const BlockScores& blocks) {
  BlockScores out = blocks;
  for (std::size_t b = 0; b < blocks.size(); ++b) averageRanks(blocks[b], out[b]);
  return out;
}

FriedmanResult friedman(const BlockScores& blocks) {
  checkBlocks("friedman", blocks, 2);
  FriedmanResult r{};
  r.blocks = blocks.size();
  r.treatments = blocks.front().size();
  const double m = static_cast<double>(r.blocks);
  const double k = static_cast<double>(r.treatments);
  double ties = 0.0;
  const std::vector<double> sums = rankSums(blocks, &ties);
  double squares = 0.0;
  for (double s : sums) {
    r.mean_ranks.push_back(s / m);
    squares += s * s;
  }
  r.df = static_cast<int>(r.treatments - 1);
  const double correction = 1.0 - ties / (m * (k * k * k - k));
  if (correction <= 0.0) {
    r.statistic = r.p = r.kendall_w = kNaN;
    return r;
  }
  const double uncorrected = 12.0 / (m * k * (k + 1.0)) * squares - 3.0 * m * (k + 1.0);
  // Rounding can leave −1e−15 where every rank sum is equal.
  r.statistic = std::max(0.0, uncorrected / correction);
  r.p = chiSquareUpperTail(r.statistic, k - 1.0);
  r.kendall_w = std::min(1.0, r.statistic / (m * (k - 1.0)));
  return r;
}

PageResult pageTrend(const BlockScores& blocks, std::span<const int> predicted_ranks) {
  checkBlocks("pageTrend", blocks, 3);
  return pageTrend(
      blocks, predicted_ranks,
      pageUsesExact(blocks.size(), blocks.front().size()) ? PMethod::kExact : PMethod::kNormal);
}

PageResult pageTrend(const BlockScores& blocks, std::span<const int> predicted_ranks,
                     PMethod method) {
  checkBlocks("pageTrend", blocks, 3);
  const std::size_t k = blocks.front().size();
  std::vector<bool> seen(k + 1, false);
  if (predicted_ranks.size() != k)
    throw AnalysisError("pageTrend", "needs one predicted rank per treatment (" +
                                         std::to_string(k) + "), got " +
                                         std::to_string(predicted_ranks.size()));
  for (int c : predicted_ranks) {
    if (c < 1 || c > static_cast<int>(k) || seen[static_cast<std::size_t>(c)])
      throw AnalysisError("pageTrend",
                          "the predicted ranks must be 1.." + std::to_string(k) + ", each once");
    seen[static_cast<std::size_t>(c)] = true;
  }
  if (method == PMethod::kExact && k > kPageExactMaxTreatments)
    throw AnalysisError("pageTrend", "the exact distribution is limited to " +
                                         std::to_string(kPageExactMaxTreatments) + " treatments");
  PageResult r{};
  r.blocks = blocks.size();
  r.treatments = k;
  r.method = method;
  const std::vector<double> sums = rankSums(blocks, nullptr);
  r.l = 0.0;
  for (std::size_t j = 0; j < k; ++j) r.l += predicted_ranks[j] * sums[j];
  const double m = static_cast<double>(r.blocks);
  const double kk = static_cast<double>(k);
  if (method == PMethod::kExact) {
    r.p = pageExactUpperTail(r.l, r.blocks, k);
  } else {
    const double mean = m * kk * (kk + 1.0) * (kk + 1.0) / 4.0;
    const double variance = m * kk * kk * (kk + 1.0) * (kk * kk - 1.0) / 144.0;
    r.p = normalUpperTail((r.l - mean) / std::sqrt(variance));
  }
  return r;
}

WilcoxonResult wilcoxonSignedRank(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size())
    throw AnalysisError("wilcoxonSignedRank", "the paired samples differ in length (" +
                                                  std::to_string(x.size()) + " and " +
                                                  std::to_string(y.size()) + ")");
  WilcoxonResult r{};
  r.pairs = x.size();
  std::vector<double> d, magnitude;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (std::isnan(x[i]) || std::isnan(y[i]))
      throw AnalysisError("wilcoxonSignedRank", "pair " + std::to_string(i) + " holds a NaN");
    const double diff = x[i] - y[i];
    if (diff == 0.0) continue;  // Wilcoxon's zero method: zero differences are dropped.
    d.push_back(diff);
    magnitude.push_back(std::abs(diff));
  }
  const std::size_t n = d.size();
  r.nonzero = n;
  r.z = kNaN;
  r.method = PMethod::kNormal;
  if (n == 0) {
    r.statistic = r.p = kNaN;
    return r;
  }
  std::vector<double> ranks(n);
  const double ties = averageRanks(magnitude, ranks);
  for (std::size_t i = 0; i < n; ++i) (d[i] > 0.0 ? r.w_plus : r.w_minus) += ranks[i];
  r.statistic = std::min(r.w_plus, r.w_minus);
  const double nn = static_cast<double>(n);
  if (r.pairs <= kWilcoxonExactMaxPairs && n == r.pairs && ties == 0.0) {
    r.method = PMethod::kExact;
    // counts[s]: the subsets of the ranks 1..n with sum s; all ≤ 2⁵⁰, exact in a double.
    const std::size_t top = n * (n + 1) / 2;
    std::vector<double> counts(top + 1, 0.0);
    counts[0] = 1.0;
    for (std::size_t rank = 1; rank <= n; ++rank)
      for (std::size_t s = top; s >= rank; --s) counts[s] += counts[s - rank];
    const std::size_t w = static_cast<std::size_t>(r.w_plus);
    double below = 0.0, above = 0.0;  // counts of W+ <= w and of W+ >= w
    for (std::size_t s = 0; s <= top; ++s) {
      if (s <= w) below += counts[s];
      if (s >= w) above += counts[s];
    }
    const double total = std::ldexp(1.0, static_cast<int>(n));
    r.p = std::min(1.0, 2.0 * std::min(below, above) / total);
    return r;
  }
  const double mean = nn * (nn + 1.0) / 4.0;
  const double variance = nn * (nn + 1.0) * (2.0 * nn + 1.0) / 24.0 - ties / 48.0;
  r.z = (r.statistic - mean) / std::sqrt(variance);
  r.p = std::min(1.0, 2.0 * normalUpperTail(std::abs(r.z)));
  return r;
}

std::vector<double> holm(std::span<const double> p_values) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < p_values.size(); ++i) {
    const double p = p_values[i];
    if (std::isnan(p)) continue;
    if (!(p >= 0.0 && p <= 1.0))
      throw AnalysisError(
          "holm", "p-value " + std::to_string(i) + " is outside [0, 1]: " + std::to_string(p));
    order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p_values[a] < p_values[b]; });
  std::vector<double> out(p_values.size(), kNaN);
  const double m = static_cast<double>(order.size());
  double running = 0.0;
  for (std::size_t j = 0; j < order.size(); ++j) {
    const double adjusted = std::min(1.0, (m - static_cast<double>(j)) * p_values[order[j]]);
    running = std::max(running, adjusted);
    out[order[j]] = running;
  }
  return out;
}

}  // namespace gesturelab::analysis
