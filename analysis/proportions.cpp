#include "analysis/proportions.h"

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "analysis/error.h"

namespace gesturelab::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkCounts(const char* function, std::int64_t k, std::int64_t n) {
  if (n < 0 || k < 0 || k > n)
    throw AnalysisError(
        function, "needs 0 <= k <= n, got k = " + std::to_string(k) + ", n = " + std::to_string(n));
}

void checkConfidence(const char* function, double conf) {
  if (!(conf > 0.0 && conf < 1.0))
    throw AnalysisError(function,
                        "the confidence level must lie in (0, 1), got " + std::to_string(conf));
}

}  // namespace

Interval wilson(std::int64_t k, std::int64_t n, double conf) {
  checkCounts("wilson", k, n);
  checkConfidence("wilson", conf);
  if (n == 0) return {kNaN, kNaN};
  const double z = boost::math::quantile(boost::math::normal(), 0.5 + 0.5 * conf);
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double denom = 2.0 * (nn + z * z);
  const double centre = (2.0 * nn * p + z * z) / denom;
  const double half = z / denom * std::sqrt(4.0 * nn * p * (1.0 - p) + z * z);
  return {k == 0 ? 0.0 : centre - half, k == n ? 1.0 : centre + half};
}

Interval clopperPearson(std::int64_t k, std::int64_t n, double conf) {
  checkCounts("clopperPearson", k, n);
  checkConfidence("clopperPearson", conf);
  if (n == 0) return {kNaN, kNaN};
  const double alpha = 1.0 - conf;
  const double kk = static_cast<double>(k);
  const double nn = static_cast<double>(n);
  const double low = k == 0 ? 0.0
                            : boost::math::quantile(
                                  boost::math::beta_distribution(kk, nn - kk + 1.0), alpha / 2.0);
  const double high = k == n ? 1.0
                             : boost::math::quantile(boost::math::complement(
                                   boost::math::beta_distribution(kk + 1.0, nn - kk), alpha / 2.0));
  return {low, high};
}

double binomialGreaterP(std::int64_t k, std::int64_t n, double p0) {
  checkCounts("binomialGreaterP", k, n);
  if (!(p0 >= 0.0 && p0 <= 1.0))
    throw AnalysisError("binomialGreaterP",
                        "the chance rate p0 must lie in [0, 1], got " + std::to_string(p0));
  if (n == 0) return kNaN;
  if (k == 0) return 1.0;
  // P(X >= k) = 1 − P(X <= k − 1), from the complement (no cancellation for small p).
  return boost::math::cdf(boost::math::complement(boost::math::binomial(static_cast<double>(n), p0),
                                                  static_cast<double>(k - 1)));
}

}  // namespace gesturelab::analysis
