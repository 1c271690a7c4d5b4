// Analysis statistics benchmarks (targets: the participant bootstrap of 1,000 resamples over
// 1,000 participants' 6 × 6 confusion matrices well under 1 s; the Plackett–Luce bootstrap of
// 1,000 resamples over 1,000 participants' 24-ordering counts within a few seconds).
// Run: ./lab bench
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "analysis/stats.h"

using namespace gesturelab::analysis;

namespace {

constexpr std::size_t kParticipants = 1000;
constexpr std::size_t kDimensions = 6;
constexpr std::size_t kRoles = 4;

// 1,000 participants answering 96 forced-choice trials (16 per dimension), right with
// probability 0.4, otherwise a uniformly drawn dimension.
const std::vector<ConfusionMatrix>& confusionParticipants() {
  static const std::vector<ConfusionMatrix> people = [] {
    std::mt19937_64 engine(1);
    std::vector<ConfusionMatrix> out(kParticipants, ConfusionMatrix(kDimensions));
    for (ConfusionMatrix& m : out)
      for (std::size_t t = 0; t < 96; ++t)
        m.add(t % kDimensions, engine() % 5 < 2 ? t % kDimensions : engine() % kDimensions);
    return out;
  }();
  return people;
}

// 1,000 participants ranking the four roles three times (one ranking per intent, pooled).
const std::vector<std::vector<double>>& rankingParticipants(const Orderings& orderings) {
  static const std::vector<std::vector<double>> people = [&] {
    std::mt19937_64 engine(2);
    std::vector<std::vector<double>> out(kParticipants, std::vector<double>(orderings.size(), 0.0));
    for (std::vector<double>& counts : out)
      for (int r = 0; r < 3; ++r)
        counts[engine() % 3 == 0 ? engine() % orderings.size() : engine() % 6] += 1.0;
    return out;
  }();
  return people;
}

// Per-dimension rates, the overall rate and Wagner's Hu: 13 statistics per resample.
std::vector<double> recognition(const ConfusionMatrix& m) {
  std::vector<double> out;
  for (std::size_t i = 0; i < kDimensions; ++i)
    out.push_back(static_cast<double>(m.count(i, i)) / static_cast<double>(m.rowTotal(i)));
  out.push_back(static_cast<double>(m.correct()) / static_cast<double>(m.total()));
  for (const UnbiasedHitRate& h : unbiasedHitRates(m)) out.push_back(h.hu);
  return out;
}

void BM_BootstrapRecognition(benchmark::State& state) {
  const std::vector<ConfusionMatrix>& people = confusionParticipants();
  BootstrapOptions options;
  for (auto _ : state) {
    const BootstrapSamples s =
        bootstrapParticipants(people, ConfusionMatrix(kDimensions), recognition, options);
    const std::vector<Interval> intervals = percentileIntervals(s);
    benchmark::DoNotOptimize(intervals.data());
  }
  state.counters["resamples"] = static_cast<double>(options.resamples);
}
BENCHMARK(BM_BootstrapRecognition)->Unit(benchmark::kMillisecond);

void BM_BootstrapPlackettLuce(benchmark::State& state) {
  const Orderings orderings(kRoles);
  const std::vector<std::vector<double>>& people = rankingParticipants(orderings);
  std::vector<double> all(orderings.size(), 0.0);
  for (const std::vector<double>& p : people)
    for (std::size_t o = 0; o < all.size(); ++o) all[o] += p[o];
  PlackettLuceOptions warm;
  warm.start = plackettLuce(orderings, all).worths;
  for (auto _ : state) {
    const BootstrapSamples s = bootstrapParticipants(
        people, std::vector<double>(orderings.size(), 0.0), [&](const std::vector<double>& counts) {
          return plackettLuce(orderings, counts, warm).worths;
        });
    const std::vector<Interval> intervals = percentileIntervals(s);
    benchmark::DoNotOptimize(intervals.data());
  }
}
BENCHMARK(BM_BootstrapPlackettLuce)->Unit(benchmark::kMillisecond);

// The largest exact Page distribution the automatic rule uses: k = 8 treatments, m = 12.
void BM_PageExactLargest(benchmark::State& state) {
  std::mt19937_64 engine(3);
  BlockScores blocks(kPageExactMaxBlocksBeyondThree, std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8});
  for (auto& block : blocks) std::shuffle(block.begin(), block.end(), engine);
  const std::vector<int> predicted{1, 2, 3, 4, 5, 6, 7, 8};
  for (auto _ : state) benchmark::DoNotOptimize(pageTrend(blocks, predicted).p);
}
BENCHMARK(BM_PageExactLargest)->Unit(benchmark::kMillisecond);

}  // namespace
