#include "analysis/report_markdown.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "analysis/paper_figures.h"
#include "analysis/report_text.h"

namespace gesturelab::analysis {
namespace {

using text::fixed;
using text::md;
using text::percent;
using text::percentInterval;
using text::points;
using text::pointsInterval;
using text::pValue;

const Expectation* expectationFor(const StudyData& data, const std::string& dimension) {
  for (const Expectation& e : data.expectations)
    if (e.dimension == dimension) return &e;
  return nullptr;
}

const RankingExpectation* rankingExpectationFor(const StudyData& data, int intent, int role) {
  for (const RankingExpectation& e : data.ranking_expectations)
    if (e.intent == intent && e.role == role) return &e;
  return nullptr;
}

// The prior strength as typed: 0.5, 1, 0.001.
std::string strength(double npseudo) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", npseudo);
  return buf;
}

// Why an intent's rankings have no maximum-likelihood worths (Hunter's Assumption 1 fails).
std::string noMleReason(const Analysis& a, int intent, std::size_t m) {
  std::string reason;
  for (const RankingRow& r : a.ranking) {
    if (r.intent != intent) continue;
    const auto all = static_cast<std::int64_t>(m);
    const char* where = r.rank_counts.front() == all  ? "first"
                        : r.rank_counts.back() == all ? "last"
                                                      : nullptr;
    if (where == nullptr) continue;
    reason += (reason.empty() ? "" : "; ") + std::string(kRoleNames[r.role]) + " was ranked " +
              where + " in all " + std::to_string(m) + " rankings";
  }
  if (reason.empty()) reason = "some roles were never ranked above some others";
  return reason;
}

std::string paperText(const std::string& dimension) {
  const double rate = paperRate(dimension);
  return std::isnan(rate) ? "no figure" : percent(rate);
}

// The recognition table of `a` (the expectations column when `simulated`).
void recognitionTable(std::string& o, const StudyData& data, const Analysis& a, bool simulated) {
  o += "| dimension | n | correct | rate | Wilson 95% | Clopper-Pearson 95% | p (> 1/6) | Hu "
       "(chance) | direction | both | p both (> 1/12) | bootstrap 95% | paper §6 |";
  if (simulated) o += " expected |";
  o += "\n| --- | ---: | ---: | ---: | --- | --- | ---: | --- | ---: | ---: | ---: | --- | ---: |";
  if (simulated) o += " ---: |";
  o += "\n";
  for (const RecognitionRow& r : a.recognition) {
    o += "| " + r.dimension + " | " + std::to_string(r.n) + " | " +
         std::to_string(r.dimension_correct) + " | " + percent(r.dimension_rate) + " | " +
         percentInterval(r.wilson.low, r.wilson.high) + " | " +
         percentInterval(r.clopper_pearson.low, r.clopper_pearson.high) + " | " +
         pValue(r.p_binomial) + " | " + fixed(r.hu, 3) + " (" + fixed(r.hu_chance, 3) + ") | " +
         percent(r.direction_rate) + " | " + std::to_string(r.both_correct) + " | " +
         pValue(r.p_binomial_both) + " | " +
         percentInterval(r.boot_dimension_rate.low, r.boot_dimension_rate.high) + " | " +
         paperText(r.dimension) + " |";
    if (simulated) {
      const Expectation* e = expectationFor(data, r.dimension);
      o += " " + (e ? percent(e->rate) : std::string("–")) + " |";
    }
    o += "\n";
  }
}

// The agreement sentence (starting `agreement`) and the confusion matrix under `heading`.
void agreementAndConfusion(std::string& o, const Analysis& a, const std::string& agreement,
                           const std::string& heading) {
  o += agreement + ": Cohen's kappa " + fixed(a.kappa, 3) + "; chi-square test of independence " +
       fixed(a.chi_square.statistic, 2) + " (df " + std::to_string(a.chi_square.df) +
       "), p = " + pValue(a.chi_square.p) + ".\n\n";

  o += heading + " (true × answered: count, row %)\n\n| true \\ answered |";
  for (std::string_view n : kDimensionNames) o += " " + std::string(n) + " |";
  o += " n |\n| --- |";
  for (int j = 0; j <= kDimensionCount; ++j) o += " ---: |";
  o += "\n";
  const std::vector<double> pct = rowPercentages(a.confusion);
  for (int t = 0; t < kDimensionCount; ++t) {
    o += "| " + std::string(kDimensionNames[t]) + " |";
    for (int j = 0; j < kDimensionCount; ++j) {
      const std::string cell = std::to_string(a.confusion.count(t, j)) + " (" +
                               fixed(pct[t * kDimensionCount + j], 1) + ")";
      o += " " + (t == j ? "**" + cell + "**" : cell) + " |";
    }
    o += " " + std::to_string(a.confusion.rowTotal(t)) + " |\n";
  }
  o += "\n";
}

// Per intent of `a`: the ranking table, the tests and the post hoc comparisons, under headings
// "### PREFIXINTENT"; the simulated observer's expectations when `with_expectations`.
void rankingSections(std::string& o, const StudyData& data, const Analysis& a,
                     const std::string& prefix, bool with_expectations) {
  const bool expected = with_expectations && !data.ranking_expectations.empty();
  const double npseudo = a.options.pl_npseudo;
  const std::string worth_heading =
      npseudo > 0 ? "worth (npseudo " + strength(npseudo) + ")" : std::string("worth (MLE)");
  for (int i = 0; i < kIntentCount; ++i) {
    const RankingTestRow& t = a.ranking_tests[i];
    o += "### " + prefix + std::string(kIntentNames[i]) + " (" + std::to_string(t.m) +
         " rankings)\n\n";
    o += "| role | mean rank | first | rank 1 | rank 2 | rank 3 | rank 4 | " + worth_heading +
         " | bootstrap 95% | MLE worth |";
    if (expected) o += " expected worth | expected mean rank |";
    o += "\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: |";
    if (expected) o += " ---: | ---: |";
    o += "\n";
    for (const RankingRow& r : a.ranking) {
      if (r.intent != i) continue;
      o += "| " + std::string(kRoleNames[r.role]) + " | " + fixed(r.mean_rank, 2) + " | " +
           percent(r.first_share) + " |";
      for (std::int64_t c : r.rank_counts) o += " " + std::to_string(c) + " |";
      o += " " + fixed(r.worth_prior, 3) + " | " +
           (std::isnan(r.boot_worth_prior.low) ? std::string("–")
                                               : "[" + fixed(r.boot_worth_prior.low, 3) + ", " +
                                                     fixed(r.boot_worth_prior.high, 3) + "]") +
           " | " + fixed(r.worth, 3) + " |";
      if (expected) {
        const RankingExpectation* e = rankingExpectationFor(data, i, r.role);
        o += " " + (e ? fixed(e->worth, 3) : "–") + " | " + (e ? fixed(e->mean_rank, 2) : "–") +
             " |";
      }
      o += "\n";
    }
    if (t.m > 0 && !t.pl_mle_exists)
      o +=
          "\nNo maximum-likelihood worths (MLE –): " + noMleReason(a, i, t.m) +
          ", so Hunter's (2004) condition fails and the likelihood has no maximum (a worth "
          "would be infinite or 0)" +
          (npseudo > 0
               ? "; the worths shown use the pseudo-rankings (npseudo = " + strength(npseudo) + ")."
               : ".") +
          "\n";
    o += "\nFriedman chi2 = " + fixed(t.friedman.statistic, 3) + " (df " +
         std::to_string(t.friedman.df) + "), p = " + pValue(t.friedman.p) +
         "; Kendall's W = " + fixed(t.friedman.kendall_w, 3) +
         "; Page's L = " + fixed(t.page.l, 1) + ", p = " + pValue(t.page.p) +
         (t.m > 0 ? std::string(" (") + toString(t.page.method) + ")" : "") + ". The paper (§6, " +
         std::to_string(kPaperRankingParticipants) +
         " participants): " + std::string(kPaperRankingFindings[i]) + ".\n\n";
    o += "Wilcoxon signed-rank tests of appropriateness (W+ sums the ranks of the rankings that "
         "put the first role above the second), two-sided, Holm-adjusted over the six pairs.\n\n";
    o += "| pair | n (non-zero) | W+ | W− | p | p (Holm) |\n| --- | ---: | ---: | ---: | ---: | "
         "---: |\n";
    for (const PostHocRow& r : a.posthoc) {
      if (r.intent != i) continue;
      o += "| " + std::string(kRoleNames[r.role_a]) + " vs " + std::string(kRoleNames[r.role_b]) +
           " | " + std::to_string(r.wilcoxon.nonzero) + " | " + fixed(r.wilcoxon.w_plus, 1) +
           " | " + fixed(r.wilcoxon.w_minus, 1) + " | " + pValue(r.wilcoxon.p) + " | " +
           pValue(r.p_holm) + " |\n";
    }
    o += "\n";
  }
}

// A bar for a rate in a table cell, in steps of 2.5% (40 steps to 100%): "████▌ 22.5%".
std::string textBar(double rate) {
  if (std::isnan(rate)) return "–";
  const long steps = std::lround(std::clamp(rate, 0.0, 1.0) * 40);
  std::string bar;
  for (long i = 0; i < steps / 2; ++i) bar += "█";
  if (steps % 2 == 1) bar += "▌";
  return bar + (bar.empty() ? "" : " ") + percent(rate);
}

// The models' names, comma-separated.
std::string modelList(const Analysis& a) {
  std::string list;
  for (const std::optional<int>& m : a.models) list += (list.empty() ? "" : ", ") + modelName(m);
  return list;
}

// Each model's recognition (the bars beside the paper's figures, the table, agreement and
// confusion matrix), then the comparison of paper2005 and gesturelab.
void recognitionByModel(std::string& o, const StudyData& data, const Analysis& a) {
  o += "## Recognition by model\n\n";
  o += "The study showed clips of " + std::to_string(a.models.size()) + " expressivity models (" +
       modelList(a) +
       "): paper2005 is the paper's §5.3 as printed, gesturelab GestureLab's refined mapping";
  for (const std::optional<int>& m : a.models)
    if (!m) o += ", unnamed the stimuli whose model the database does not record";
  o += ". The sections above pool them; here each model's forced-choice trials alone, with the "
       "same measures.\n\n";
  o += "### Recognition by model beside the paper\n\n| dimension |";
  for (const ModelAnalysis& m : a.by_model) o += " " + modelName(m.model) + " |";
  o += " paper §6 |\n| --- |";
  for (std::size_t i = 0; i <= a.by_model.size(); ++i) o += " --- |";
  o += "\n";
  for (std::size_t d = 0; d < a.recognition.size(); ++d) {
    const std::string& dimension = a.recognition[d].dimension;
    o += "| " + dimension + " |";
    for (const ModelAnalysis& m : a.by_model) {
      const RecognitionRow& r = m.tables.recognition[d];
      o += " " + textBar(r.dimension_rate) + " (n " + std::to_string(r.n) + ") |";
    }
    const double paper = paperRate(dimension);
    o += " " + (std::isnan(paper) ? std::string("no figure") : textBar(paper)) + " |\n";
  }
  o += "\n";
  for (const ModelAnalysis& m : a.by_model) {
    const std::string name = modelName(m.model);
    o += "### " + name + ": recognition\n\n";
    recognitionTable(o, data, m.tables, false);
    o += "\n";
    agreementAndConfusion(o, m.tables, "Agreement over " + name + "'s confusion matrix",
                          "### " + name + ": confusion matrix");
  }
  const std::string a_name(kModelNames[kReferenceModel]), b_name(kModelNames[kCandidateModel]);
  o += "### Model comparison: " + b_name + " − " + a_name + "\n\n";
  if (a.model_comparison.empty()) {
    o += "No comparison: it needs forced-choice trials of both " + a_name + " and " + b_name +
         ".\n\n";
    return;
  }
  o += "Per dimension, the difference in recognition rate " + b_name + " − " + a_name +
       " (each model's responses pooled, in percentage points), its participant-bootstrap 95% "
       "interval (participants resampled, each with their answers under both models), and the "
       "paired sign-flip permutation test on each participant's difference in proportion "
       "correct (two-sided; exact over all 2^n sign vectors up to " +
       std::to_string(kSignFlipExactMaxParticipants) + " participants, otherwise " +
       std::to_string(kDefaultSignFlipPermutations) +
       " random ones), Holm-adjusted over the six dimensions. A participant who answered a "
       "dimension under one model only is left out of its row.\n\n";
  o += "| dimension | participants | " + a_name + " | " + b_name +
       " | difference | bootstrap 95% | p | p (Holm) | test |\n| --- | ---: | ---: | ---: | "
       "---: | --- | ---: | ---: | --- |\n";
  for (const ModelComparisonRow& r : a.model_comparison) {
    const ModelComparison& c = r.comparison;
    o += "| " + r.dimension + " | " + std::to_string(c.participants) + " | " + percent(c.rate_a) +
         " (" + std::to_string(c.correct_a) + "/" + std::to_string(c.total_a) + ") | " +
         percent(c.rate_b) + " (" + std::to_string(c.correct_b) + "/" + std::to_string(c.total_b) +
         ") | " + points(c.difference) + " | " +
         pointsInterval(c.boot_difference.low, c.boot_difference.high) + " | " + pValue(c.p) +
         " | " + pValue(r.p_holm) + " | " +
         (c.participants > 0
              ? std::string(toString(c.method)) + " (" + std::to_string(c.permutations) + ")"
              : std::string("–")) +
         " |\n";
  }
  o += "\n";
}

// The title, the counts of participants and responses, the options and the simulation's
// settings.
void header(std::string& o, const StudyData& data, const Analysis& a) {
  o += "# GestureLab analysis of " + md(std::filesystem::path(data.path).filename().string()) +
       "\n\n";
  std::size_t completed = 0;
  for (const ParticipantSummary& p : a.participants) completed += p.completed ? 1 : 0;
  o += "Schema version " + std::to_string(data.schema_version) + "; " +
       std::to_string(a.participants.size()) + " participants (" + std::to_string(completed) +
       " completed), " + std::to_string(a.included_participants) + " analysed; " +
       std::to_string(data.responses.size()) + " responses, of which " +
       std::to_string(a.forced_choice_responses) + " forced-choice and " +
       std::to_string(a.ranking_responses) + " ranking responses analysed, " +
       std::to_string(a.practice_responses) + " practice responses left out, " +
       std::to_string(a.excluded_responses) + " responses of excluded participants left out.\n\n";
  o += "Options: incomplete participants " +
       std::string(a.options.include_incomplete ? "kept" : "left out") +
       "; participants with more than " + std::to_string(a.options.max_failed_checks) +
       " failed attention checks left out" +
       (a.attention_recorded ? "" : " (the study recorded no attention checks)") + "; " +
       (a.options.bootstrap_resamples > 0
            ? std::to_string(a.options.bootstrap_resamples) +
                  " participant bootstrap resamples, seed " + std::to_string(a.options.seed)
            : std::string("no bootstrap")) +
       ".\n\n";
  if (!data.simulation_info.empty()) {
    o += "Simulated study:";
    for (const auto& [k, v] : data.simulation_info) o += " " + md(k) + " = " + md(v) + ";";
    o += "\n\n";
  }
}

void exclusions(std::string& o, const Analysis& a) {
  o += "## Exclusions\n\n";
  bool any = false;
  for (const ParticipantSummary& p : a.participants) {
    if (p.included) continue;
    if (!any) o += "| participant | reason |\n| --- | --- |\n";
    any = true;
    o += "| " + md(p.id) + " | " + md(p.exclusion) + " |\n";
  }
  o += any ? "\n" : "No participant was excluded.\n\n";
}

// One split of the recognition rates (rows of kDimensionCount + 1 per group), by `by`.
void splitTable(std::string& o, const std::vector<SplitRow>& rows, const std::string& by) {
  o += "### Recognition by " + by + "\n\n| " + by + " |";
  for (std::string_view n : kDimensionNames) o += " " + std::string(n) + " |";
  o += " all |\n| --- |";
  for (int j = 0; j <= kDimensionCount; ++j) o += " ---: |";
  o += "\n";
  for (std::size_t i = 0; i < rows.size(); i += kDimensionCount + 1) {
    o += "| " + md(rows[i].group) + " |";
    for (int j = 0; j <= kDimensionCount; ++j) {
      const SplitRow& r = rows[i + j];
      o += " " + percent(r.dimension_rate) + " (" + std::to_string(r.n) + ") |";
    }
    o += "\n";
  }
  o += "\n";
}

// The single-parameter test: recognition, the paper's figures, agreement and confusion, the
// splits, and each model's recognition.
void singleParameterSection(std::string& o, const StudyData& data, const Analysis& a) {
  const bool simulated = !data.expectations.empty();
  o += "## Single-parameter test: recognition\n\n";
  o += "A response is correct when it names the dimension that changed (the paper's measure); "
       "the direction rate is the share of those that also name the direction. Intervals are "
       "95% two-sided; p is the one-sided binomial test against chance (1/6; 1/12 for dimension "
       "and direction).\n\n";
  if (!a.by_model.empty())
    o += "The tables of this section pool the " + std::to_string(a.models.size()) + " models (" +
         modelList(a) + "); \"Recognition by model\" below gives each alone.\n\n";
  recognitionTable(o, data, a, simulated);
  o += "\nThe paper (§6): " + std::to_string(kPaperSingleParameterParticipants) + " participants; ";
  for (int d = 0; d < kDimensionCount; ++d)
    o += std::string(kDimensionTitles[d]) + " " + paperText(std::string(kDimensionNames[d])) +
         " (" + std::string(kPaperDimensionRemarks[d]) + ")" +
         (d + 1 < kDimensionCount ? "; " : ".");
  o += "\n\n";
  agreementAndConfusion(o, a, "Agreement over the confusion matrix", "### Confusion matrix");
  splitTable(o, a.by_utterance, "utterance");
  splitTable(o, a.by_direction, "direction");
  o += "The direction is the trial's correct_direction: the change from the first clip to the "
       "second.\n\n";
  if (!a.by_model.empty()) recognitionByModel(o, data, a);
}

// The combined test: how the rankings are tested and estimated, the pooled tables and each
// model's.
void combinedSection(std::string& o, const StudyData& data, const Analysis& a) {
  o += "## Combined test: rankings\n\n";
  const double npseudo = a.options.pl_npseudo;
  o += "Rank 1 is the most appropriate for the intent. Friedman's test (tie-corrected) and "
       "Kendall's W test whether the roles differ; Page's L tests the predicted order strong > "
       "slight > neutral > inconsistent on appropriateness (5 − rank); worths are Plackett-Luce "
       "(Hunter 2004's MM algorithm)";
  o += npseudo > 0
           ? " with pseudo-rankings of prior strength npseudo = " + strength(npseudo) +
                 ": every role beats, and is beaten by, a hypothetical ghost item with weight " +
                 strength(npseudo) +
                 " each (the R package PlackettLuce's method and default; Turner et al. 2020), "
                 "which makes them exist for any rankings and shrinks them towards equal worths; "
                 "with participant-bootstrap 95% intervals. The plain maximum-likelihood worths "
                 "(MLE) are shown beside them where they exist.\n\n"
           : ", the plain maximum-likelihood estimate (npseudo = 0, no pseudo-rankings), with "
             "participant-bootstrap 95% intervals; they do not exist when a role is always "
             "ranked first or last.\n\n";
  if (!a.by_model.empty())
    o += "These sections pool the " + std::to_string(a.models.size()) + " models (" + modelList(a) +
         "); \"Rankings by model\" below gives each alone.\n\n";
  rankingSections(o, data, a, "", true);
  if (!a.by_model.empty()) {
    o += "## Rankings by model\n\nEach model's ranking trials alone, with the same tables and "
         "tests (the simulated observer's expectations are shown with the pooled tables "
         "only).\n\n";
    for (const ModelAnalysis& m : a.by_model)
      rankingSections(o, data, m.tables, modelName(m.model) + ": ", false);
  }
}

// The files written beside the report.
void filesSection(std::string& o, const Analysis& a) {
  o += "## Files\n\nrecognition.csv, confusion.csv, agreement.csv, recognition_by_utterance.csv, "
       "recognition_by_direction.csv, participants.csv, ranking.csv, ranking_tests.csv, "
       "ranking_posthoc.csv, responses_long.csv";
  if (!a.by_model.empty())
    o += ", recognition_by_model.csv, confusion_by_model.csv, agreement_by_model.csv, "
         "ranking_by_model.csv, ranking_tests_by_model.csv, ranking_posthoc_by_model.csv";
  if (!a.model_comparison.empty()) o += ", model_comparison.csv";
  o += " (docs/formats.md section 16), report.html.\n";
}

}  // namespace

std::string markdownReport(const StudyData& data, const Analysis& a) {
  std::string o;
  header(o, data, a);
  exclusions(o, a);
  singleParameterSection(o, data, a);
  combinedSection(o, data, a);
  filesSection(o, a);
  return o;
}

}  // namespace gesturelab::analysis
