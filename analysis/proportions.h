// A proportion k / n: confidence intervals and the one-sided binomial test against chance.
#pragma once

#include <cstdint>

#include "analysis/stats_common.h"

namespace gesturelab::analysis {

// Wilson's (1927) score interval for k successes in n trials, two-sided at level conf, without
// continuity correction (Newcombe 1998, method 3; scipy's proportion_ci(method='wilson')):
//   z = Φ⁻¹((1 + conf) / 2),  p = k / n,
//   centre = (2np + z²) / (2(n + z²)),  half = z·√(4np(1 − p) + z²) / (2(n + z²)),
//   [centre − half, centre + half], with low = 0 exactly when k = 0 and high = 1 when k = n.
// n = 0: both ends NaN. Preconditions (AnalysisError otherwise): 0 <= k <= n, 0 < conf < 1.
Interval wilson(std::int64_t k, std::int64_t n, double conf = kDefaultConfidence);

// The Clopper–Pearson (1934) "exact" interval, two-sided at level conf, α = 1 − conf:
//   low = Beta⁻¹(α/2; k, n − k + 1) (0 when k = 0),
//   high = Beta⁻¹(1 − α/2; k + 1, n − k) (1 when k = n).
// n = 0: both ends NaN. Preconditions as wilson().
Interval clopperPearson(std::int64_t k, std::int64_t n, double conf = kDefaultConfidence);

// The one-sided binomial test's p-value P(X >= k) for X ~ Binomial(n, p0) (H1: the rate exceeds
// p0; scipy's binomtest(alternative='greater')). k = 0 gives 1. n = 0: NaN.
// Preconditions: 0 <= k <= n, 0 <= p0 <= 1.
double binomialGreaterP(std::int64_t k, std::int64_t n, double p0);

}  // namespace gesturelab::analysis
