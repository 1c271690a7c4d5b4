// The participant-level bootstrap (Efron 1979): resample participants with replacement, sum
// their aggregates, compute the statistics of each resample; percentile intervals.
//
// Determinism: one std::mt19937_64 seeded with the seed (its single-integer constructor,
// whose output the C++ standard fixes), consumed in order: resample 0's n draws, then resample
// 1's, …; an index in [0, n) is drawn from a 64-bit output x by rejection — x is redrawn while
// x < 2⁶⁴ mod n — and then taken as x mod n (unbiased). std::uniform_int_distribution is not
// used: its algorithm differs between standard libraries. The same seed, participant count and
// resample count give the same resamples on every machine and in every run.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "analysis/error.h"
#include "analysis/stats_common.h"

namespace gesturelab::analysis {

struct BootstrapOptions {
  std::size_t resamples = kDefaultBootstrapResamples;
  std::uint64_t seed = kDefaultBootstrapSeed;
};

// The draws: resamples of n participant indices, in the order documented above.
class ParticipantSampler {
 public:
  // n = participants >= 1 (AnalysisError otherwise).
  ParticipantSampler(std::uint64_t seed, std::size_t participants);
  // One index, uniform in [0, n).
  std::size_t nextIndex();
  // One resample: n indices drawn with replacement, in draw order, into indices (resized).
  void nextResample(std::vector<std::size_t>& indices);

 private:
  std::mt19937_64 engine_;
  std::uint64_t n_;
  std::uint64_t reject_below_;  // 2⁶⁴ mod n
};

// The statistics of every resample: values[s][r] is statistic s in resample r.
struct BootstrapSamples {
  std::size_t resamples = 0;
  std::vector<std::vector<double>> values;
};

namespace detail {
// sum += x for an aggregate with operator+= (ConfusionMatrix), element-wise for a vector of
// numbers (ordering counts).
template <typename Aggregate>
void accumulate(Aggregate& sum, const Aggregate& x) {
  if constexpr (requires { sum += x; }) {
    sum += x;
  } else {
    if (sum.size() != x.size()) throw AnalysisError("bootstrap", "aggregates differ in size");
    for (std::size_t i = 0; i < x.size(); ++i) sum[i] += x[i];
  }
}
}  // namespace detail

// participants[i]: participant i's aggregate (a ConfusionMatrix, a std::vector<double> of
// ordering counts, or any type with operator+=); zero: the empty aggregate; statistic: a
// function from a summed aggregate to a std::vector<double> of a fixed length S (AnalysisError
// when the length changes). Each resample sums the aggregates of n participants drawn with
// replacement and records statistic(sum). No participants: every value is NaN (statistic(zero)
// is called once to learn S).
template <typename Aggregate, typename Statistic>
BootstrapSamples bootstrapParticipants(std::span<const Aggregate> participants,
                                       const Aggregate& zero, Statistic&& statistic,
                                       const BootstrapOptions& options = {}) {
  BootstrapSamples out;
  out.resamples = options.resamples;
  if (participants.empty()) {
    const std::size_t s = statistic(zero).size();
    out.values.assign(s, std::vector<double>(options.resamples, std::nan("")));
    return out;
  }
  ParticipantSampler sampler(options.seed, participants.size());
  std::vector<std::size_t> indices;
  Aggregate sum = zero;
  for (std::size_t r = 0; r < options.resamples; ++r) {
    sampler.nextResample(indices);
    sum = zero;
    for (std::size_t i : indices) detail::accumulate(sum, participants[i]);
    const std::vector<double> v = statistic(static_cast<const Aggregate&>(sum));
    if (r == 0) out.values.assign(v.size(), std::vector<double>(options.resamples));
    if (v.size() != out.values.size())
      throw AnalysisError("bootstrap", "the statistic's length changed between resamples");
    for (std::size_t s = 0; s < v.size(); ++s) out.values[s][r] = v[s];
  }
  return out;
}

// The same for participants kept in a std::vector (a span does not deduce from one).
template <typename Aggregate, typename Statistic>
BootstrapSamples bootstrapParticipants(const std::vector<Aggregate>& participants,
                                       const Aggregate& zero, Statistic&& statistic,
                                       const BootstrapOptions& options = {}) {
  return bootstrapParticipants(std::span<const Aggregate>(participants), zero, statistic, options);
}

// The percentile interval of values at level conf: the (1 − conf)/2 and (1 + conf)/2
// quantiles with linear interpolation between order statistics (Hyndman & Fan 1996 type 7,
// numpy's default: h = (N − 1)·q, x_(⌊h⌋) + (h − ⌊h⌋)(x_(⌊h⌋+1) − x_(⌊h⌋))). NaN values (a
// resample where the statistic is undefined) are left out; none left: NaN interval.
// Precondition: 0 < conf < 1.
Interval percentileInterval(std::span<const double> values, double conf = kDefaultConfidence);

// percentileInterval of every statistic of samples, in order.
std::vector<Interval> percentileIntervals(const BootstrapSamples& samples,
                                          double conf = kDefaultConfidence);

// How many values are not NaN (the resamples an interval rests on).
std::size_t countDefined(std::span<const double> values);

}  // namespace gesturelab::analysis
