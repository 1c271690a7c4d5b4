#include "analysis/tables.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <span>

#include "analysis/bootstrap.h"
#include "analysis/error.h"
#include "analysis/plackett_luce.h"
#include "analysis/proportions.h"

namespace gesturelab::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double ratio(double a, double b) { return b > 0 ? a / b : kNaN; }

// Whether an answered attention check failed (tables.h states the rule).
bool attentionFailed(const Trial& t, const Response& r) {
  if (r.attention_passed) return !*r.attention_passed;
  if (r.dimension != t.correct_dimension) return true;
  return t.correct_direction && r.direction != t.correct_direction;
}

// Counts of one recognition cell: n, dimension correct, both correct.
struct Counts {
  std::int64_t n = 0, correct = 0, both = 0;
  void add(bool dim_ok, bool both_ok) {
    ++n;
    correct += dim_ok ? 1 : 0;
    both += both_ok ? 1 : 0;
  }
};

SplitRow splitRow(const std::string& group, const std::string& dimension, const Counts& c) {
  SplitRow row;
  row.group = group;
  row.dimension = dimension;
  row.n = c.n;
  row.dimension_correct = c.correct;
  row.both_correct = c.both;
  row.dimension_rate = ratio(static_cast<double>(c.correct), static_cast<double>(c.n));
  row.direction_rate = ratio(static_cast<double>(c.both), static_cast<double>(c.correct));
  row.wilson = wilson(c.correct, c.n);
  row.p_binomial = binomialGreaterP(c.correct, c.n, kDimensionChance);
  return row;
}

void addSplit(std::vector<SplitRow>& out, const std::string& group,
              const std::array<Counts, kDimensionCount>& counts) {
  Counts all;
  for (int d = 0; d < kDimensionCount; ++d) {
    out.push_back(splitRow(group, std::string(kDimensionNames[d]), counts[d]));
    all.n += counts[d].n;
    all.correct += counts[d].correct;
    all.both += counts[d].both;
  }
  out.push_back(splitRow(group, "all", all));
}

// The recognition aggregate of a participant for the bootstrap: the 6 × 6 confusion counts
// (row-major), then the six both-correct counts.
constexpr std::size_t kAggregateSize = kDimensionCount * kDimensionCount + kDimensionCount;

// Dimension and direction rates, per dimension then "all" (14 values), from an aggregate.
std::vector<double> recognitionRates(const std::vector<double>& a) {
  std::vector<double> out;
  double n_all = 0, correct_all = 0, both_all = 0;
  for (int d = 0; d < kDimensionCount; ++d) {
    double n = 0;
    for (int j = 0; j < kDimensionCount; ++j) n += a[d * kDimensionCount + j];
    const double correct = a[d * kDimensionCount + d];
    const double both = a[kDimensionCount * kDimensionCount + d];
    out.push_back(ratio(correct, n));
    out.push_back(ratio(both, correct));
    n_all += n;
    correct_all += correct;
    both_all += both;
  }
  out.push_back(ratio(correct_all, n_all));
  out.push_back(ratio(both_all, correct_all));
  return out;
}

// Which trials a set of tables counts: all of them, or one model's.
struct Scope {
  bool all = true;
  std::optional<int> model;  // when !all: this model's trials only (nullopt: unnamed)
  bool has(const Trial& t) const { return all || t.model == model; }
};

// What one pass over the responses counts for the tables of one scope.
struct Tally {
  explicit Tally(std::size_t participants) : np(participants) {
    for (auto& c : ordering_counts) c.assign(np, std::vector<double>(orderings.size(), 0.0));
    for (auto& h : has_ranking) h.assign(np, false);
  }

  std::size_t np;
  // Recognition: counts overall, per participant, per utterance and per direction.
  std::array<Counts, kDimensionCount> dims{};
  std::map<std::string, std::array<Counts, kDimensionCount>> by_utterance;
  std::array<std::array<Counts, kDimensionCount>, 2> by_direction{};
  std::vector<std::vector<double>> aggregates =
      std::vector<std::vector<double>>(np, std::vector<double>(kAggregateSize, 0.0));
  std::vector<bool> has_fc = std::vector<bool>(np, false);
  // Rankings: per intent, the ordering counts per participant and the blocks.
  const Orderings orderings{kRoleCount};
  std::array<std::vector<std::vector<double>>, kIntentCount> ordering_counts;
  std::array<std::vector<bool>, kIntentCount> has_ranking;
  std::array<BlockScores, kIntentCount> blocks;
  std::array<std::array<std::array<std::int64_t, kRoleCount>, kRoleCount>, kIntentCount>
      rank_counts{};  // [intent][role][rank - 1]
};

void countForcedChoice(const Trial& t, const Response& r, Tally& tally, Analysis& a) {
  ParticipantSummary& p = a.participants[t.participant];
  const int truth = *t.correct_dimension;
  const int answered = *r.dimension;
  const bool dim_ok = answered == truth;
  const bool both_ok = dim_ok && r.direction == t.correct_direction;
  tally.dims[truth].add(dim_ok, both_ok);
  tally.by_utterance[t.utterance][truth].add(dim_ok, both_ok);
  tally.by_direction[*t.correct_direction][truth].add(dim_ok, both_ok);
  a.confusion.add(static_cast<std::size_t>(truth), static_cast<std::size_t>(answered));
  std::vector<double>& agg = tally.aggregates[t.participant];
  agg[truth * kDimensionCount + answered] += 1;
  if (both_ok) agg[kDimensionCount * kDimensionCount + truth] += 1;
  tally.has_fc[t.participant] = true;
  ++p.forced_choice;
  p.dimension_correct += dim_ok ? 1 : 0;
  p.both_correct += both_ok ? 1 : 0;
  ++a.forced_choice_responses;
}

void countRanking(const Trial& t, const Response& r, Tally& tally, Analysis& a) {
  const int intent = *t.intent;
  const std::array<int, kRoleCount>& order = *r.ranking;
  tally.ordering_counts[intent][t.participant][tally.orderings.indexOf(order)] += 1;
  tally.has_ranking[intent][t.participant] = true;
  std::vector<double> appropriateness(kRoleCount);
  for (int pos = 0; pos < kRoleCount; ++pos) {
    appropriateness[order[pos]] = kRoleCount + 1 - (pos + 1);  // 5 − rank
    ++tally.rank_counts[intent][order[pos]][pos];
  }
  tally.blocks[intent].push_back(std::move(appropriateness));
  ++a.participants[t.participant].rankings;
  ++a.ranking_responses;
}

// Counts the responses of the trials in `scope` (practice and excluded participants' responses
// only by number) and each participant's rates.
Tally countResponses(const StudyData& data, Analysis& a, const Scope& scope) {
  Tally tally(data.participants.size());
  for (const Response& r : data.responses) {
    const Trial& t = data.trials[r.trial];
    if (!scope.has(t)) continue;
    const ParticipantSummary& p = a.participants[t.participant];
    if (t.kind == TrialKind::kPractice) {
      ++a.practice_responses;
      continue;
    }
    if (!p.included) {
      ++a.excluded_responses;
      continue;
    }
    if (t.kind == TrialKind::kForcedChoice) {
      countForcedChoice(t, r, tally, a);
    } else if (t.kind == TrialKind::kRanking) {
      countRanking(t, r, tally, a);
    }
  }
  for (ParticipantSummary& p : a.participants) {
    p.dimension_rate =
        ratio(static_cast<double>(p.dimension_correct), static_cast<double>(p.forced_choice));
    p.direction_rate =
        ratio(static_cast<double>(p.both_correct), static_cast<double>(p.dimension_correct));
  }
  return tally;
}

// The recognition table (per dimension, then "all"), the agreement over the confusion matrix and
// the splits by utterance and direction.
void recognitionTables(const Tally& tally, Analysis& a) {
  const std::vector<UnbiasedHitRate> hu = unbiasedHitRates(a.confusion);
  Counts all;
  double hu_sum = 0, hu_chance_sum = 0;
  int hu_defined = 0;
  for (int d = 0; d <= kDimensionCount; ++d) {
    const bool total = d == kDimensionCount;
    const Counts& c = total ? all : tally.dims[d];
    RecognitionRow row;
    row.dimension = total ? "all" : std::string(kDimensionNames[d]);
    row.n = c.n;
    row.dimension_correct = c.correct;
    row.both_correct = c.both;
    row.dimension_rate = ratio(static_cast<double>(c.correct), static_cast<double>(c.n));
    row.direction_rate = ratio(static_cast<double>(c.both), static_cast<double>(c.correct));
    row.both_rate = ratio(static_cast<double>(c.both), static_cast<double>(c.n));
    row.wilson = wilson(c.correct, c.n);
    row.clopper_pearson = clopperPearson(c.correct, c.n);
    row.p_binomial = binomialGreaterP(c.correct, c.n, kDimensionChance);
    row.p_binomial_both = binomialGreaterP(c.both, c.n, kBothChance);
    if (total) {
      row.hu = hu_defined > 0 ? hu_sum / hu_defined : kNaN;
      row.hu_chance = hu_defined > 0 ? hu_chance_sum / hu_defined : kNaN;
    } else {
      row.hu = hu[d].hu;
      row.hu_chance = hu[d].chance;
      if (!std::isnan(hu[d].hu)) {
        hu_sum += hu[d].hu;
        hu_chance_sum += hu[d].chance;
        ++hu_defined;
      }
      all.n += c.n;
      all.correct += c.correct;
      all.both += c.both;
    }
    row.boot_dimension_rate = row.boot_direction_rate = Interval{kNaN, kNaN};
    a.recognition.push_back(row);
  }
  a.kappa = cohensKappa(a.confusion);
  a.chi_square = chiSquareIndependence(a.confusion);
  for (const auto& [utterance, counts] : tally.by_utterance)
    addSplit(a.by_utterance, utterance, counts);
  for (int dir = 0; dir < 2; ++dir)
    addSplit(a.by_direction, std::string(kDirectionNames[dir]), tally.by_direction[dir]);
}

// The recognition table's participant-bootstrap intervals: participants who gave forced-choice
// responses, resampled whole (Efron 1979).
void bootstrapRecognition(const Tally& tally, const BootstrapOptions& boot, Analysis& a) {
  std::vector<std::vector<double>> sample;
  for (std::size_t i = 0; i < tally.np; ++i)
    if (tally.has_fc[i]) sample.push_back(tally.aggregates[i]);
  const BootstrapSamples s =
      bootstrapParticipants(std::span<const std::vector<double>>(sample),
                            std::vector<double>(kAggregateSize, 0.0), recognitionRates, boot);
  for (int d = 0; d <= kDimensionCount; ++d) {
    a.recognition[d].boot_dimension_rate = percentileInterval(s.values[2 * d]);
    a.recognition[d].boot_direction_rate = percentileInterval(s.values[2 * d + 1]);
  }
}

// One intent's Plackett-Luce worths: the MLE and with the prior, and their participant-bootstrap
// intervals (NaN without resamples or rankings).
struct Worths {
  PlackettLuceResult pl, pl_prior;
  std::vector<Interval> worth_ci = std::vector<Interval>(kRoleCount, Interval{kNaN, kNaN});
  std::vector<Interval> prior_ci = std::vector<Interval>(kRoleCount, Interval{kNaN, kNaN});
};

Worths rankingWorths(const Tally& tally, int intent, const AnalysisOptions& options,
                     const BootstrapOptions& boot) {
  const Orderings& orderings = tally.orderings;
  const std::size_t m = tally.blocks[intent].size();
  std::vector<double> total_counts(orderings.size(), 0.0);
  std::vector<std::vector<double>> sample;
  for (std::size_t i = 0; i < tally.np; ++i) {
    if (!tally.has_ranking[intent][i]) continue;
    sample.push_back(tally.ordering_counts[intent][i]);
    for (std::size_t o = 0; o < orderings.size(); ++o) total_counts[o] += sample.back()[o];
  }
  Worths w;
  w.pl = m > 0 ? plackettLuce(orderings, total_counts) : PlackettLuceResult{};
  PlackettLuceOptions prior;
  prior.npseudo = options.pl_npseudo;
  w.pl_prior = m > 0 ? plackettLuce(orderings, total_counts, prior) : PlackettLuceResult{};
  if (boot.resamples > 0 && m > 0) {
    const PlackettLuceResult& pl = w.pl;
    // One pass over the resamples: the MLE's worths (when the full sample has an MLE; each
    // resample starts from its worths) and the prior's, roles 0..3 then 4..7.
    PlackettLuceOptions plo;
    plo.start = pl.worths;
    PlackettLuceOptions prior_start = prior;
    if (!std::isnan(w.pl_prior.worths[0])) prior_start.start = w.pl_prior.worths;
    const BootstrapSamples s = bootstrapParticipants(
        std::span<const std::vector<double>>(sample), std::vector<double>(orderings.size(), 0.0),
        [&](const std::vector<double>& counts) {
          std::vector<double> v = pl.mle_exists ? plackettLuce(orderings, counts, plo).worths
                                                : std::vector<double>(kRoleCount, kNaN);
          const std::vector<double> pw = plackettLuce(orderings, counts, prior_start).worths;
          v.insert(v.end(), pw.begin(), pw.end());
          return v;
        },
        boot);
    for (int role = 0; role < kRoleCount; ++role) {
      if (pl.mle_exists) w.worth_ci[role] = percentileInterval(s.values[role]);
      w.prior_ci[role] = percentileInterval(s.values[kRoleCount + role]);
    }
  }
  return w;
}

// One intent's rows of the ranking table: rank counts, mean rank, first share and worths per role.
void rankingRows(const Tally& tally, int intent, const Worths& w, Analysis& a) {
  const std::size_t m = tally.blocks[intent].size();
  for (int role = 0; role < kRoleCount; ++role) {
    RankingRow row;
    row.intent = intent;
    row.role = role;
    row.n = static_cast<std::int64_t>(m);
    row.rank_counts = tally.rank_counts[intent][role];
    double rank_sum = 0;
    for (int k = 0; k < kRoleCount; ++k)
      rank_sum += static_cast<double>(row.rank_counts[k]) * (k + 1);
    row.mean_rank = ratio(rank_sum, static_cast<double>(m));
    row.first_share = ratio(static_cast<double>(row.rank_counts[0]), static_cast<double>(m));
    row.worth = w.pl.worths.empty() ? kNaN : w.pl.worths[role];
    row.boot_worth = w.worth_ci[role];
    row.worth_prior = w.pl_prior.worths.empty() ? kNaN : w.pl_prior.worths[role];
    row.boot_worth_prior = w.prior_ci[role];
    a.ranking.push_back(row);
  }
}

// One intent's tests: Friedman and Page over the blocks, with the worths' convergence.
RankingTestRow rankingTest(const BlockScores& b, int intent, const Worths& w,
                           const AnalysisOptions& options) {
  const std::size_t m = b.size();
  RankingTestRow test;
  test.intent = intent;
  test.m = m;
  test.pl_mle_exists = w.pl.mle_exists;
  test.pl_converged = w.pl.converged;
  test.pl_npseudo = options.pl_npseudo;
  test.pl_prior_converged = w.pl_prior.converged;
  if (m > 0) {
    test.friedman = friedman(b);
    test.page = pageTrend(b, kPagePredictedRanks);
  } else {
    test.friedman = FriedmanResult{
        0, kRoleCount, std::vector<double>(kRoleCount, kNaN), kNaN, kRoleCount - 1, kNaN, kNaN};
    test.page = PageResult{0, kRoleCount, kNaN, kNaN, PMethod::kExact};
  }
  return test;
}

// One intent's post-hoc comparisons: Wilcoxon signed-rank per pair of roles, Holm-adjusted.
void postHoc(const BlockScores& b, int intent, Analysis& a) {
  std::vector<PostHocRow> pairs;
  std::vector<double> raw;
  for (int ra = 0; ra < kRoleCount; ++ra)
    for (int rb = ra + 1; rb < kRoleCount; ++rb) {
      std::vector<double> x, y;
      for (const std::vector<double>& block : b) {
        x.push_back(block[ra]);
        y.push_back(block[rb]);
      }
      PostHocRow row;
      row.intent = intent;
      row.role_a = ra;
      row.role_b = rb;
      row.wilcoxon = wilcoxonSignedRank(x, y);
      raw.push_back(row.wilcoxon.p);
      pairs.push_back(row);
    }
  const std::vector<double> adjusted = holm(raw);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    pairs[i].p_holm = adjusted[i];
    a.posthoc.push_back(pairs[i]);
  }
}

// Counts the analysed responses of the trials in `scope` into `a` (whose options and exclusions
// are set) and computes every table from them.
void fillTables(const StudyData& data, Analysis& a, const Scope& scope) {
  const AnalysisOptions& options = a.options;
  const Tally tally = countResponses(data, a, scope);
  recognitionTables(tally, a);
  BootstrapOptions boot;
  boot.resamples = options.bootstrap_resamples;
  boot.seed = options.seed;
  if (boot.resamples > 0) bootstrapRecognition(tally, boot, a);
  for (int intent = 0; intent < kIntentCount; ++intent) {
    const Worths w = rankingWorths(tally, intent, options, boot);
    rankingRows(tally, intent, w, a);
    a.ranking_tests.push_back(rankingTest(tally.blocks[intent], intent, w, options));
    postHoc(tally.blocks[intent], intent, a);
  }
}
// Per dimension, then "all", compareModels over the included participants' forced-choice
// answers: paper2005 (kReferenceModel) as A, gesturelab (kCandidateModel) as B.
std::vector<ModelComparisonRow> compareTheModels(const StudyData& data, const Analysis& a) {
  const std::size_t np = data.participants.size();
  // [dimension or kDimensionCount for "all"][participant]
  std::vector<std::vector<PairedRecognition>> pairs(kDimensionCount + 1,
                                                    std::vector<PairedRecognition>(np));
  for (const Response& r : data.responses) {
    const Trial& t = data.trials[r.trial];
    if (t.kind != TrialKind::kForcedChoice || !a.participants[t.participant].included) continue;
    if (t.model != kReferenceModel && t.model != kCandidateModel) continue;
    const bool reference = t.model == kReferenceModel;
    const std::int64_t correct = r.dimension == t.correct_dimension ? 1 : 0;
    for (const int d : {*t.correct_dimension, kDimensionCount}) {
      PairedRecognition& p = pairs[d][t.participant];
      (reference ? p.correct_a : p.correct_b) += correct;
      (reference ? p.total_a : p.total_b) += 1;
    }
  }
  ModelComparisonOptions mco;
  mco.bootstrap.resamples = a.options.bootstrap_resamples;
  mco.bootstrap.seed = a.options.seed;
  std::vector<ModelComparisonRow> rows;
  std::vector<double> p;
  for (int d = 0; d <= kDimensionCount; ++d) {
    ModelComparisonRow row;
    row.dimension = d == kDimensionCount ? "all" : std::string(kDimensionNames[d]);
    row.comparison = compareModels(pairs[d], mco);
    if (d < kDimensionCount) p.push_back(row.comparison.p);
    rows.push_back(std::move(row));
  }
  const std::vector<double> adjusted = holm(p);
  for (int d = 0; d < kDimensionCount; ++d) rows[d].p_holm = adjusted[d];
  rows[kDimensionCount].p_holm = kNaN;
  return rows;
}

// The participants with their attention checks and exclusions (tables.h states the rules),
// before any response is counted.
Analysis exclusions(const StudyData& data, const AnalysisOptions& options) {
  Analysis a;
  a.options = options;
  const std::size_t np = data.participants.size();
  for (const Trial& t : data.trials) a.attention_recorded |= t.kind == TrialKind::kAttention;
  a.participants.resize(np);
  for (std::size_t i = 0; i < np; ++i) {
    a.participants[i].id = data.participants[i].id;
    a.participants[i].completed = data.participants[i].completed_at.has_value();
  }
  for (const Response& r : data.responses) {
    const Trial& t = data.trials[r.trial];
    if (t.kind != TrialKind::kAttention) continue;
    ParticipantSummary& p = a.participants[t.participant];
    ++p.attention_checks;
    if (attentionFailed(t, r)) ++p.attention_failed;
  }
  for (ParticipantSummary& p : a.participants) {
    std::vector<std::string> reasons;
    if (!p.completed && !options.include_incomplete) reasons.push_back("incomplete");
    if (a.attention_recorded && p.attention_failed > options.max_failed_checks)
      reasons.push_back(std::to_string(p.attention_failed) +
                        " attention checks failed (more than " +
                        std::to_string(options.max_failed_checks) + ")");
    for (const std::string& r : reasons) p.exclusion += (p.exclusion.empty() ? "" : "; ") + r;
    p.included = reasons.empty();
    a.included_participants += p.included ? 1 : 0;
  }
  return a;
}

// Which models the included participants' forced-choice and ranking responses are of:
// [0] unnamed, [1 + i] kModelNames[i].
std::array<bool, kModelCount + 1> modelsSeen(const StudyData& data, const Analysis& a) {
  std::array<bool, kModelCount + 1> seen{};
  for (const Response& r : data.responses) {
    const Trial& t = data.trials[r.trial];
    if (a.participants[t.participant].included &&
        (t.kind == TrialKind::kForcedChoice || t.kind == TrialKind::kRanking))
      seen[t.model ? *t.model + 1 : 0] = true;
  }
  return seen;
}

}  // namespace

Analysis analyze(const StudyData& data, const AnalysisOptions& options) {
  if (options.max_failed_checks < 0)
    throw AnalysisError("--max-failed-checks",
                        std::to_string(options.max_failed_checks) + " is negative");
  if (!(options.pl_npseudo >= 0.0) || std::isinf(options.pl_npseudo))
    throw AnalysisError("pl_npseudo", "the Plackett-Luce prior strength must be finite and >= 0");
  Analysis a = exclusions(data, options);
  const Analysis excluded = a;  // the exclusions, before any response is counted

  fillTables(data, a, Scope{});

  // The models of the analysed responses; with more than one, each model's own tables.
  const std::array<bool, kModelCount + 1> seen = modelsSeen(data, a);
  for (int slot = 0; slot <= kModelCount; ++slot)
    if (seen[slot]) a.models.push_back(slot == 0 ? std::nullopt : std::optional<int>(slot - 1));
  if (a.models.size() > 1)
    for (const std::optional<int>& model : a.models) {
      ModelAnalysis m{model, excluded};
      fillTables(data, m.tables, Scope{false, model});
      m.tables.models = {model};
      a.by_model.push_back(std::move(m));
    }
  if (seen[kReferenceModel + 1] && seen[kCandidateModel + 1])
    a.model_comparison = compareTheModels(data, a);
  return a;
}

std::string modelName(const std::optional<int>& model) {
  return model ? std::string(kModelNames[*model]) : std::string("unnamed");
}

std::vector<bool> includedParticipants(const Analysis& analysis) {
  std::vector<bool> out;
  for (const ParticipantSummary& p : analysis.participants) out.push_back(p.included);
  return out;
}

}  // namespace gesturelab::analysis
