// A confusion matrix (true category × answered category) and the agreement statistics on it:
// Wagner's unbiased hit rate, Cohen's kappa, the chi-square test of independence.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gesturelab::analysis {

// K × K counts; row = the true category, column = the category answered. Cheap to copy and to
// add (a per-participant matrix is the bootstrap's aggregate, analysis/bootstrap.h).
class ConfusionMatrix {
 public:
  // A K × K matrix of zeros. K >= 1 (AnalysisError otherwise).
  explicit ConfusionMatrix(std::size_t categories);

  std::size_t categories() const { return k_; }

  // The count of (true, answered); both < categories() (AnalysisError otherwise).
  std::int64_t count(std::size_t true_category, std::size_t answered) const;
  // Adds n >= 0 responses to (true, answered).
  void add(std::size_t true_category, std::size_t answered, std::int64_t n = 1);

  // Element-wise sum; both matrices must have the same K (AnalysisError otherwise).
  ConfusionMatrix& operator+=(const ConfusionMatrix& other);

  std::int64_t total() const;
  // How many stimuli of this true category were answered (the row's sum).
  std::int64_t rowTotal(std::size_t true_category) const;
  // How many times this category was answered (the column's sum).
  std::int64_t columnTotal(std::size_t answered) const;
  // The diagonal's sum: responses that named the true category.
  std::int64_t correct() const;

  // Row-major counts, K·K entries.
  const std::vector<std::int64_t>& counts() const { return counts_; }

  bool operator==(const ConfusionMatrix&) const = default;

 private:
  std::size_t k_;
  std::vector<std::int64_t> counts_;
};

// Wagner's (1993) unbiased hit rate of one category and its chance proportion.
struct UnbiasedHitRate {
  // Hu_i = a_ii² / (row_i · col_i): the hit rate times the precision of the answer i.
  //   row_i = 0 (the category was never shown): NaN;
  //   row_i > 0, col_i = 0 (never answered, so no hits): 0.
  double hu;
  // The chance proportion p_c = (row_i / N)·(col_i / N), the Hu expected if answers were
  // independent of the stimulus; NaN when N = 0.
  double chance;
};

// One entry per category, in the matrix's order.
std::vector<UnbiasedHitRate> unbiasedHitRates(const ConfusionMatrix& m);

// Cohen's (1960) kappa over all categories: (p_o − p_e) / (1 − p_e), with
// p_o = Σ a_ii / N and p_e = Σ row_i·col_i / N². NaN when N = 0 or p_e = 1 (every response in
// one row and the same column: agreement beyond chance is undefined).
double cohensKappa(const ConfusionMatrix& m);

// Pearson's chi-square test of independence of true and answered category.
struct ChiSquareResult {
  // Σ (O − E)² / E over the cells of the non-empty rows and columns, E = row·col / N; no
  // continuity correction (also when df = 1).
  double statistic;
  // (r − 1)(c − 1) with r, c the numbers of NON-EMPTY rows and columns: a category never shown
  // (empty row) or never answered (empty column) is dropped before the test, since its expected
  // counts are all 0.
  int df;
  // P(χ²_df >= statistic); 1 when df = 0 (one row or one column left: statistic 0);
  // NaN when N = 0.
  double p;
  std::size_t rows_used;
  std::size_t columns_used;
};
ChiSquareResult chiSquareIndependence(const ConfusionMatrix& m);

// Row percentages, row-major K·K: 100 · a_ij / row_i; a row with no responses is all NaN.
std::vector<double> rowPercentages(const ConfusionMatrix& m);

}  // namespace gesturelab::analysis
