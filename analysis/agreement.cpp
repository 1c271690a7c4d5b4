#include "analysis/agreement.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <limits>
#include <string>

#include "analysis/error.h"

namespace gesturelab::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkCell(std::size_t true_category, std::size_t answered, std::size_t k) {
  if (true_category >= k || answered >= k)
    throw AnalysisError("ConfusionMatrix", "cell (" + std::to_string(true_category) + ", " +
                                               std::to_string(answered) + ") outside a " +
                                               std::to_string(k) + " x " + std::to_string(k) +
                                               " matrix");
}

}  // namespace

ConfusionMatrix::ConfusionMatrix(std::size_t categories)
    : k_(categories), counts_(categories * categories, 0) {
  if (categories == 0) throw AnalysisError("ConfusionMatrix", "needs at least one category");
}

std::int64_t ConfusionMatrix::count(std::size_t true_category, std::size_t answered) const {
  checkCell(true_category, answered, k_);
  return counts_[true_category * k_ + answered];
}

void ConfusionMatrix::add(std::size_t true_category, std::size_t answered, std::int64_t n) {
  checkCell(true_category, answered, k_);
  if (n < 0) throw AnalysisError("ConfusionMatrix", "a count to add must not be negative");
  counts_[true_category * k_ + answered] += n;
}

ConfusionMatrix& ConfusionMatrix::operator+=(const ConfusionMatrix& other) {
  if (other.k_ != k_)
    throw AnalysisError("ConfusionMatrix", "cannot add a " + std::to_string(other.k_) +
                                               "-category matrix to a " + std::to_string(k_) +
                                               "-category one");
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  return *this;
}

std::int64_t ConfusionMatrix::total() const {
  std::int64_t sum = 0;
  for (std::int64_t c : counts_) sum += c;
  return sum;
}

std::int64_t ConfusionMatrix::rowTotal(std::size_t true_category) const {
  std::int64_t sum = 0;
  for (std::size_t j = 0; j < k_; ++j) sum += count(true_category, j);
  return sum;
}

std::int64_t ConfusionMatrix::columnTotal(std::size_t answered) const {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < k_; ++i) sum += count(i, answered);
  return sum;
}

std::int64_t ConfusionMatrix::correct() const {
  std::int64_t sum = 0;
  for (std::size_t i = 0; i < k_; ++i) sum += counts_[i * k_ + i];
  return sum;
}

std::vector<UnbiasedHitRate> unbiasedHitRates(const ConfusionMatrix& m) {
  const double n = static_cast<double>(m.total());
  std::vector<UnbiasedHitRate> out;
  out.reserve(m.categories());
  for (std::size_t i = 0; i < m.categories(); ++i) {
    const double row = static_cast<double>(m.rowTotal(i));
    const double col = static_cast<double>(m.columnTotal(i));
    const double hit = static_cast<double>(m.count(i, i));
    UnbiasedHitRate h{};
    // Wagner (1993): Hu = a_ii² / (row_i col_i). Never shown: undefined; shown but never
    // answered: no hits, 0.
    h.hu = row == 0.0 ? kNaN : (col == 0.0 ? 0.0 : hit * hit / (row * col));
    h.chance = n == 0.0 ? kNaN : (row / n) * (col / n);
    out.push_back(h);
  }
  return out;
}

double cohensKappa(const ConfusionMatrix& m) {
  const double n = static_cast<double>(m.total());
  if (n == 0.0) return kNaN;
  double expected = 0.0;
  for (std::size_t i = 0; i < m.categories(); ++i)
    expected += static_cast<double>(m.rowTotal(i)) * static_cast<double>(m.columnTotal(i));
  const double pe = expected / (n * n);
  const double po = static_cast<double>(m.correct()) / n;
  if (pe == 1.0) return kNaN;
  return (po - pe) / (1.0 - pe);
}

ChiSquareResult chiSquareIndependence(const ConfusionMatrix& m) {
  const std::size_t k = m.categories();
  std::vector<double> rows(k), cols(k);
  for (std::size_t i = 0; i < k; ++i) {
    rows[i] = static_cast<double>(m.rowTotal(i));
    cols[i] = static_cast<double>(m.columnTotal(i));
  }
  ChiSquareResult r{};
  for (std::size_t i = 0; i < k; ++i) {
    if (rows[i] > 0.0) ++r.rows_used;
    if (cols[i] > 0.0) ++r.columns_used;
  }
  const double n = static_cast<double>(m.total());
  if (n == 0.0) {
    r.statistic = kNaN;
    r.df = 0;
    r.p = kNaN;
    return r;
  }
  r.df = static_cast<int>((r.rows_used - 1) * (r.columns_used - 1));
  double sum = 0.0;
  for (std::size_t i = 0; i < k; ++i) {
    if (rows[i] == 0.0) continue;
    for (std::size_t j = 0; j < k; ++j) {
      if (cols[j] == 0.0) continue;
      const double e = rows[i] * cols[j] / n;
      const double d = static_cast<double>(m.count(i, j)) - e;
      sum += d * d / e;
    }
  }
  if (r.df == 0) {
    // One row or one column: observed equals expected in every cell.
    r.statistic = 0.0;
    r.p = 1.0;
    return r;
  }
  r.statistic = sum;
  r.p = boost::math::cdf(
      boost::math::complement(boost::math::chi_squared(static_cast<double>(r.df)), sum));
  return r;
}

std::vector<double> rowPercentages(const ConfusionMatrix& m) {
  const std::size_t k = m.categories();
  std::vector<double> out(k * k);
  for (std::size_t i = 0; i < k; ++i) {
    const double row = static_cast<double>(m.rowTotal(i));
    for (std::size_t j = 0; j < k; ++j)
      out[i * k + j] = row == 0.0 ? kNaN : 100.0 * static_cast<double>(m.count(i, j)) / row;
  }
  return out;
}

}  // namespace gesturelab::analysis
