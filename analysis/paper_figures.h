// The figures the paper publishes for its evaluation (Hartmann, Mancini & Pelachaud 2005, §6
// "Evaluation"), the one place they are written down; the reports show them beside a study's own.
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string_view>

#include "analysis/study_data.h"

namespace gesturelab::analysis {

// §6, first test: forced-choice comparisons of pairs of videos, one dimension changed.
inline constexpr int kPaperSingleParameterParticipants = 52;
// Share of modifications correctly attributed to the dimension, kDimensionNames order; Overall
// Activation has no published figure ("not well recognized").
inline constexpr std::array<std::optional<double>, kDimensionCount> kPaperDimensionRates = {
    std::nullopt, 0.726, 0.738, 0.339, 0.323, 0.280};
// "41.3% of participants were able to perceive changes in expressivity parameters and attribute
// those changes to the correct parameters".
inline constexpr double kPaperOverallRate = 0.413;
inline constexpr std::array<std::string_view, kDimensionCount> kPaperDimensionRemarks = {
    "not well recognized",
    "recognised best",
    "recognised best",
    "judged incorrectly more often; correct still the most frequent answer",
    "judged incorrectly more often; correct still the most frequent answer",
    "frequently interpreted as Power"};

// The published rate of a dimension name, or of "all" (kPaperOverallRate); NaN where the paper
// gives none.
inline double paperRate(std::string_view dimension) {
  if (dimension == "all") return kPaperOverallRate;
  const std::optional<int> d = dimensionIndex(dimension);
  if (!d || !kPaperDimensionRates[*d]) return std::numeric_limits<double>::quiet_NaN();
  return *kPaperDimensionRates[*d];
}

// §6, second test: 54 participants ranked four clips (neutral, strongly and slightly
// expressive, inconsistent) from the most to the least appropriate for the intent. The paper
// gives findings, not numbers, kIntentNames order.
inline constexpr int kPaperRankingParticipants = 54;
inline constexpr std::array<std::string_view, kIntentCount> kPaperRankingFindings = {
    "the coherent performance preferred over neutral and inconsistent",
    "similar to abrupt: the coherent performance preferred", "more ambiguous"};

}  // namespace gesturelab::analysis
