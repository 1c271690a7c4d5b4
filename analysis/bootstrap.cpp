#include "analysis/bootstrap.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace gesturelab::analysis {

ParticipantSampler::ParticipantSampler(std::uint64_t seed, std::size_t participants)
    : engine_(seed), n_(participants) {
  if (participants == 0) throw AnalysisError("bootstrap", "no participants to resample");
  // 2⁶⁴ mod n, computed in 64-bit arithmetic as (2⁶⁴ − n) mod n.
  reject_below_ = (0 - n_) % n_;
}

std::size_t ParticipantSampler::nextIndex() {
  std::uint64_t x = engine_();
  while (x < reject_below_) x = engine_();
  return static_cast<std::size_t>(x % n_);
}

void ParticipantSampler::nextResample(std::vector<std::size_t>& indices) {
  indices.resize(static_cast<std::size_t>(n_));
  for (std::size_t& i : indices) i = nextIndex();
}

Interval percentileInterval(std::span<const double> values, double conf) {
  if (!(conf > 0.0 && conf < 1.0))
    throw AnalysisError("percentileInterval",
                        "the confidence level must lie in (0, 1), got " + std::to_string(conf));
  std::vector<double> sorted;
  sorted.reserve(values.size());
  for (double v : values)
    if (!std::isnan(v)) sorted.push_back(v);
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (sorted.empty()) return {kNaN, kNaN};
  std::sort(sorted.begin(), sorted.end());
  const auto quantile = [&](double q) {
    const double h = static_cast<double>(sorted.size() - 1) * q;
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
  };
  return {quantile((1.0 - conf) / 2.0), quantile((1.0 + conf) / 2.0)};
}

std::vector<Interval> percentileIntervals(const BootstrapSamples& samples, double conf) {
  std::vector<Interval> out;
  out.reserve(samples.values.size());
  for (const std::vector<double>& values : samples.values)
    out.push_back(percentileInterval(values, conf));
  return out;
}

std::size_t countDefined(std::span<const double> values) {
  return static_cast<std::size_t>(
      std::count_if(values.begin(), values.end(), [](double v) { return !std::isnan(v); }));
}

}  // namespace gesturelab::analysis
