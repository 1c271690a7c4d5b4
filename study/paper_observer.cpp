#include "study/paper_observer.h"

#include <algorithm>

#include "study/error.h"

namespace gesturelab::study {
namespace {

// The observer's model (docs/design.md, "Simulated participants: the paper observer").
// Diagonal: §6's published rates (Spatial Extent 72.6%, Temporal Extent 73.8%, Fluidity 33.9%,
// Power 32.3%, Repetition 28.0%); Overall Activation is "not well recognized" and not given, so
// it is the value that makes the mean of the six equal the published overall 41.3% (equal
// numbers of trials per dimension): 6 × 0.413 − (0.726 + 0.738 + 0.339 + 0.323 + 0.280) = 0.072.
// Off the diagonal (not published; chosen): Fluidity's and Power's errors spread so that the
// correct answer "still had the highest number of responses"; Repetition is "frequently
// interpreted as Power", here more often (0.34) than correctly (0.28); Overall Activation, the
// quantity of movement, is mostly taken for Spatial Extent and Repetition.
Observer makePaperObserver() {
  Observer o;
  o.name = "paper";
  //            answered:  oac    spc    tmp    flt    pwr    rep
  o.confusion = {{{0.072, 0.300, 0.180, 0.120, 0.140, 0.188},    // oac
                  {0.070, 0.726, 0.050, 0.050, 0.060, 0.044},    // spc
                  {0.040, 0.040, 0.738, 0.070, 0.070, 0.042},    // tmp
                  {0.080, 0.100, 0.170, 0.339, 0.200, 0.111},    // flt
                  {0.080, 0.120, 0.200, 0.170, 0.323, 0.107},    // pwr
                  {0.090, 0.080, 0.110, 0.100, 0.340, 0.280}}};  // rep
  // Not published: the paper reports attribution only. Larger for the dimensions recognised
  // best, a little above chance for Overall Activation.
  o.direction_accuracy = {0.60, 0.90, 0.90, 0.75, 0.75, 0.80};
  // Rankings (§6: the coherent abrupt and vigorous performances preferred over neutral and
  // inconsistent, sluggish ambiguous). Roles: neutral, strong, slight, inconsistent.
  o.worths = {{{0.15, 0.45, 0.30, 0.10},    // abrupt
               {0.18, 0.40, 0.30, 0.12},    // vigorous
               {0.25, 0.27, 0.26, 0.22}}};  // sluggish
  o.attention_pass = 0.97;
  o.incomplete = 0.05;
  return o;
}

std::string str(std::string_view v) { return std::string(v); }

}  // namespace

const Observer& paperObserver() {
  static const Observer o = makePaperObserver();
  return o;
}

const Observer& observerNamed(const std::string& name) {
  if (name == "paper") return paperObserver();
  throw StudyError("--observer", "unknown observer '" + name + "' (known: paper)");
}

std::vector<ExpectationRow> expectedRecognition(const Observer& o,
                                                const std::array<int, 6>& trials) {
  std::vector<ExpectationRow> rows;
  double sum_trials = 0, sum_rate = 0, sum_both = 0;
  for (int d = 0; d < 6; ++d) {
    if (trials[d] <= 0) continue;
    const double rate = o.confusion[d][d];
    rows.push_back({str(kDimensions[d]), rate, o.direction_accuracy[d]});
    sum_trials += trials[d];
    sum_rate += trials[d] * rate;
    sum_both += trials[d] * rate * o.direction_accuracy[d];
  }
  if (sum_trials > 0)
    rows.push_back({"all", sum_rate / sum_trials, sum_rate > 0 ? sum_both / sum_rate : 0.0});
  return rows;
}

std::vector<RankingExpectationRow> expectedRanking(const Observer& o,
                                                   const std::array<bool, 3>& intents) {
  std::vector<RankingExpectationRow> rows;
  for (int i = 0; i < 3; ++i) {
    if (!intents[i]) continue;
    const auto& w = o.worths[i];
    std::array<double, 4> mean_rank{}, first{};
    // Every order of the four roles with its Plackett-Luce probability.
    std::array<int, 4> order = {0, 1, 2, 3};
    do {
      double prob = 1, left = w[0] + w[1] + w[2] + w[3];
      for (int k = 0; k < 4; ++k) {
        prob *= w[order[k]] / left;
        left -= w[order[k]];
      }
      for (int k = 0; k < 4; ++k) mean_rank[order[k]] += prob * (k + 1);
      first[order[0]] += prob;
    } while (std::next_permutation(order.begin(), order.end()));
    for (int r = 0; r < 4; ++r)
      rows.push_back({str(kIntents[i]), str(kRoles[r]), w[r], mean_rank[r], first[r]});
  }
  return rows;
}

}  // namespace gesturelab::study
