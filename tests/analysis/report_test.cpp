// The report: the CSVs' fixed headers, the files written all or nothing, deterministic bytes for
// a database and seed, and what a simulated study's report shows (expectations, charts).
#include "analysis/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

#include "analysis/database.h"
#include "analysis/error.h"
#include "analysis/tables.h"
#include "base/file_io.h"
#include "study/simulate.h"
#include "study/study_set.h"
#include "study_fixture.h"
#include "temp_dir.h"

namespace gesturelab::analysis {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// A simulated study of the shipped paper.xml definition over a set of the paper's design, made
// once for the suite.
const std::string& simulatedDb() {
  static const TempDir dir("gesturelab_report_db");  // removed at exit
  static const std::string db = [] {
    testing::writeSet(dir.file("set"), testing::paperDesignSpec());
    const std::string path = dir.file("study.sqlite");
    study::SimulationOptions so;
    so.participants = 30;
    so.seed = 11;
    study::simulate(
        path,
        study::loadSimulatedStudy(testing::sourcePath("study/studies/paper.xml"), dir.file("set")),
        so);
    return path;
  }();
  return db;
}

std::map<std::string, std::string> render(const std::string& db, std::size_t resamples,
                                          std::uint64_t seed) {
  AnalysisOptions o;
  o.bootstrap_resamples = resamples;
  o.seed = seed;
  const StudyData data = readStudy(db);
  std::map<std::string, std::string> files;
  for (ReportFile& f : renderReport(data, analyze(data, o))) files[f.name] = f.content;
  return files;
}

std::string firstLine(const std::string& s) { return s.substr(0, s.find('\n')); }

TEST(Report, TheCsvsStartWithTheDocumentedHeaders) {
  const auto files = render(simulatedDb(), 50, 1);
  const std::map<std::string, std::string> headers = {
      {"recognition.csv",
       "dimension,n,dimension_correct,dimension_rate,wilson_low,wilson_high,cp_low,cp_high,"
       "p_binomial,hu,hu_chance,both_correct,direction_rate"},
      {"confusion.csv", "true_dimension,answered_dimension,count"},
      {"ranking.csv", "intent,role,n,mean_rank,first_share"},
      {"ranking_tests.csv", "intent,m,friedman_chi2,friedman_p,kendall_w,page_l,page_p"},
      {"responses_long.csv", "participant_id,"},
  };
  for (const auto& [name, header] : headers) {
    ASSERT_TRUE(files.contains(name)) << name;
    const std::string line = firstLine(files.at(name));
    EXPECT_EQ(line.substr(0, header.size()), header) << name;
    EXPECT_TRUE(line.size() == header.size() || line[header.size()] == ',' || header.back() == ',')
        << name << ": " << line;
  }
  // One row per dimension and "all"; 36 confusion cells; 12 ranking rows; one per response.
  const auto lines = [](const std::string& s) { return std::count(s.begin(), s.end(), '\n'); };
  EXPECT_EQ(lines(files.at("recognition.csv")), 1 + 7);
  EXPECT_EQ(lines(files.at("confusion.csv")), 1 + 36);
  EXPECT_EQ(lines(files.at("ranking.csv")), 1 + 12);
  EXPECT_EQ(lines(files.at("ranking_tests.csv")), 1 + 3);
  EXPECT_EQ(lines(files.at("responses_long.csv")),
            1 + static_cast<long>(readStudy(simulatedDb()).responses.size()));
}

TEST(Report, DeterministicForADatabaseAndSeed) {
  const auto a = render(simulatedDb(), 100, 5);
  const auto b = render(simulatedDb(), 100, 5);
  const auto c = render(simulatedDb(), 100, 6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.at("recognition.csv"), c.at("recognition.csv")) << "the seed drives the bootstrap";
  EXPECT_EQ(a.at("confusion.csv"), c.at("confusion.csv"));
}

TEST(Report, SimulatedStudyShowsExpectationsPaperAndEveryChart) {
  const auto files = render(simulatedDb(), 200, 1);
  const std::string& md = files.at("report.md");
  EXPECT_NE(md.find("| expected |"), std::string::npos);
  EXPECT_NE(md.find("| paper §6 |"), std::string::npos);
  EXPECT_NE(md.find("72.6%"), std::string::npos) << "the paper's Spatial Extent figure";
  const std::string& html = files.at("report.html");
  for (const char* chart : {"recognition", "confusion", "mean-ranks", "worths"})
    EXPECT_NE(html.find(std::string("data-chart=\"") + chart + "\""), std::string::npos) << chart;
  // Self-contained: no scripts, no external resources.
  for (const char* banned : {"<script", "src=", "href=", "@import", "url("})
    EXPECT_EQ(html.find(banned), std::string::npos) << banned;
  // Bootstrap intervals hold their point estimates.
  AnalysisOptions o;
  o.bootstrap_resamples = 200;
  const Analysis a = analyze(readStudy(simulatedDb()), o);
  for (const RecognitionRow& r : a.recognition) {
    EXPECT_LE(r.boot_dimension_rate.low, r.dimension_rate) << r.dimension;
    EXPECT_GE(r.boot_dimension_rate.high, r.dimension_rate) << r.dimension;
  }
  for (const RankingRow& r : a.ranking) {
    EXPECT_LE(r.boot_worth.low, r.worth);
    EXPECT_GE(r.boot_worth.high, r.worth);
  }
}

// 120 participants, one abrupt ranking each, all putting strong first: no maximum-likelihood
// Plackett-Luce worths exist. The report's worths use the pseudo-rankings and say so.
TEST(Report, WorthsWithThePriorWhenOneRoleAlwaysWins) {
  const TempDir dir("gesturelab_report_strong");
  const std::string db = dir.file("strong.sqlite");
  std::string sql = R"sql(PRAGMA user_version = 1;
CREATE TABLE participants(id TEXT PRIMARY KEY, external_id TEXT, seed INTEGER, created_at TEXT,
                          completed_at TEXT);
CREATE TABLE trials(participant_id TEXT, idx INTEGER, kind TEXT, stimulus_ids TEXT,
                    correct_dimension TEXT, correct_direction TEXT, intent TEXT,
                    PRIMARY KEY(participant_id, idx));
CREATE TABLE responses(participant_id TEXT, trial_idx INTEGER, answered_at TEXT, rt_ms INTEGER,
                       dimension TEXT, direction TEXT, ranking TEXT, plays INTEGER,
                       PRIMARY KEY(participant_id, trial_idx));
BEGIN;
)sql";
  const char* rest[] = {R"("slight", "neutral", "inconsistent")",
                        R"("neutral", "slight", "inconsistent")",
                        R"("slight", "inconsistent", "neutral")"};
  for (int p = 0; p < 120; ++p) {
    const std::string id = "'s" + std::to_string(p) + "'";
    sql += "INSERT INTO participants VALUES (" + id +
           ", NULL, 1, '2026-12-03T09:00:00Z', '2026-12-03T09:20:00Z');\n";
    sql += "INSERT INTO trials VALUES (" + id +
           ", 0, 'ranking', '[\"fig2-neutral\", \"fig2-abrupt-strong\", \"fig2-abrupt-slight\", "
           "\"fig2-abrupt-inconsistent\"]', NULL, NULL, 'abrupt');\n";
    sql += "INSERT INTO responses VALUES (" + id +
           ", 0, '2026-12-03T09:07:00Z', 40000, NULL, NULL, '[\"strong\", " + rest[p % 3] +
           "]', 4);\n";
  }
  testing::makeDatabase(db, sql + "COMMIT;\n");
  AnalysisOptions o;
  o.bootstrap_resamples = 100;
  const StudyData data = readStudy(db);
  const Analysis a = analyze(data, o);
  ASSERT_EQ(a.ranking_tests[0].m, 120u);
  EXPECT_FALSE(a.ranking_tests[0].pl_mle_exists);
  EXPECT_TRUE(a.ranking_tests[0].pl_prior_converged);
  EXPECT_EQ(a.ranking_tests[0].pl_npseudo, kPlackettLuceDefaultPseudo);
  for (const RankingRow& r : a.ranking) {
    if (r.intent != 0) continue;
    EXPECT_TRUE(std::isnan(r.worth)) << "the plain MLE does not exist";
    EXPECT_GT(r.worth_prior, 0.0);
    EXPECT_LE(r.boot_worth_prior.low, r.worth_prior);
    EXPECT_GE(r.boot_worth_prior.high, r.worth_prior);
  }
  EXPECT_GT(a.ranking[1].worth_prior, a.ranking[2].worth_prior) << "strong > slight";
  std::map<std::string, std::string> files;
  for (ReportFile& f : renderReport(data, a)) files[f.name] = f.content;
  const std::string& md = files.at("report.md");
  EXPECT_NE(md.find("npseudo = 0.5"), std::string::npos);
  EXPECT_NE(md.find("| worth (npseudo 0.5) | bootstrap 95% | MLE worth |"), std::string::npos);
  EXPECT_NE(md.find("strong was ranked first in all 120 rankings"), std::string::npos);
  // The strong row: mean rank 1, first 100%, the counts, then the worth and its interval.
  const std::size_t at = md.find("| strong | 1.00 | 100.0% | 120 | 0 | 0 | 0 | ");
  ASSERT_NE(at, std::string::npos) << md;
  const std::string row = md.substr(at, md.find('\n', at) - at);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", a.ranking[1].worth_prior);
  EXPECT_NE(row.find(std::string("| ") + buf + " | ["), std::string::npos) << row;
  EXPECT_TRUE(row.ends_with("| – |")) << "the MLE column: " << row;
  const std::string& html = files.at("report.html");
  EXPECT_NE(html.find("npseudo = 0.5"), std::string::npos);
  EXPECT_NE(html.find(std::string("<td>") + buf + "</td>"), std::string::npos);
  const std::string csv = files.at("ranking.csv");
  EXPECT_NE(firstLine(csv).find(",worth_prior,worth_prior_boot_low,worth_prior_boot_high"),
            std::string::npos);
  EXPECT_NE(firstLine(files.at("ranking_tests.csv")).find(",pl_npseudo"), std::string::npos);
  // npseudo = 0 reports the plain MLE and says so.
  o.pl_npseudo = 0;
  const Analysis mle = analyze(data, o);
  EXPECT_TRUE(std::isnan(mle.ranking[1].worth_prior));
  std::map<std::string, std::string> mle_files;
  for (ReportFile& f : renderReport(data, mle)) mle_files[f.name] = f.content;
  EXPECT_NE(mle_files.at("report.md").find("| worth (MLE) |"), std::string::npos);
  o.pl_npseudo = -1;
  EXPECT_THROW(analyze(data, o), AnalysisError);
}

TEST(Report, WrittenAllOrNothing) {
  const TempDir dir("gesturelab_report");
  const std::vector<ReportFile> files = {{"a.csv", "x\n"}, {"report.md", "# r\n"}};
  // A new directory appears complete, with no temporary beside it.
  writeReport(dir.file("out"), files);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out"});
  EXPECT_EQ(base::readFile(dir.file("out/a.csv")), "x\n");
  // An existing one: its files replaced, others left.
  base::writeFileAtomic(dir.file("out/notes.txt"), "mine");
  writeReport(dir.file("out"), {{"a.csv", "y\n"}});
  EXPECT_EQ(base::readFile(dir.file("out/a.csv")), "y\n");
  EXPECT_EQ(base::readFile(dir.file("out/notes.txt")), "mine");
  // A file in the way, a missing parent: errors, nothing created.
  base::writeFileAtomic(dir.file("file"), "f");
  EXPECT_THROW(writeReport(dir.file("file"), files), AnalysisError);
  EXPECT_EQ(base::readFile(dir.file("file")), "f");
  EXPECT_THROW(writeReport(dir.file("missing/out"), files), AnalysisError);
  // A file that cannot be written (a name that is a directory): the new directory never
  // appears and its temporary is gone.
  EXPECT_THROW(writeReport(dir.file("out2"), {{"a.csv", "x"}, {"", "y"}}), AnalysisError);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"file", "out"}));
}

TEST(Report, NegativeMaxFailedChecksIsAnError) {
  AnalysisOptions o;
  o.max_failed_checks = -1;
  EXPECT_THROW(analyze(readStudy(simulatedDb()), o), AnalysisError);
}

}  // namespace
}  // namespace gesturelab::analysis
