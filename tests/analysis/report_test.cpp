// The report: the CSVs' fixed headers, the files written all or nothing, deterministic bytes for
// a database and seed, and what a simulated study's report shows (expectations, charts).
#include "analysis/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "analysis/database.h"
#include "analysis/error.h"
#include "analysis/tables.h"
#include "base/file_io.h"
#include "study/simulate.h"
#include "study_fixture.h"
#include "temp_dir.h"

namespace gesturelab::analysis {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

// A simulated study, made once for the suite.
const std::string& simulatedDb() {
  static const TempDir dir("gesturelab_report_db");  // removed at exit
  static const std::string db = [] {
    const std::string path = dir.file("study.sqlite");
    study::SimulationOptions so;
    so.participants = 30;
    so.seed = 11;
    study::simulate(path, so);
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
