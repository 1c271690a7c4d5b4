// End-to-end reference: small study databases given as SQL (fixtures/reference/*.sql) analysed
// through the reader, the exclusions and the tables, their CSVs compared with the values that
// fixtures/reference/make_reference.py computed independently (scipy, numpy), to 1e-9. The
// statistics themselves are checked in stats_test.cpp; this suite checks that the right
// responses reach them: practice left out, exclusions, directions, splits, ranking roles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <string>

#include "analysis/database.h"
#include "analysis/report_csv.h"
#include "analysis/tables.h"
#include "base/file_io.h"
#include "study_fixture.h"
#include "temp_dir.h"

namespace gesturelab::analysis {
namespace {

using testing::parseCsv;
using testing::sourcePath;
using testing::TempDir;

struct Case {
  std::string name, sql;
  bool include_incomplete;
  int max_failed_checks;
  friend void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }
};

// The cases of make_reference.py.
const Case kCases[] = {
    {"mixed", "mixed.sql", false, 1},
    {"mixed_all", "mixed.sql", true, 2},
    {"single", "single.sql", false, 1},
    {"allwrong", "allwrong.sql", false, 1},
};

// How many leading columns make a row's key, per output file.
const std::map<std::string, int> kKeyColumns = {{"recognition.csv", 1},
                                                {"confusion.csv", 2},
                                                {"agreement.csv", 0},
                                                {"recognition_by_utterance.csv", 2},
                                                {"recognition_by_direction.csv", 2},
                                                {"participants.csv", 1},
                                                {"ranking.csv", 2},
                                                {"ranking_tests.csv", 1},
                                                {"ranking_posthoc.csv", 3}};

// file -> key -> column -> value, from the report's CSV text.
using Table = std::map<std::string, std::map<std::string, std::string>>;
Table index(const std::string& file, const std::string& csv) {
  const auto rows = parseCsv(csv);
  Table out;
  const int keys = kKeyColumns.at(file);
  for (std::size_t r = 1; r < rows.size(); ++r) {
    std::string key;
    for (int k = 0; k < keys; ++k) key += (k == 0 ? "" : "/") + rows[r][k];
    EXPECT_FALSE(out.contains(key)) << file << ": key '" << key << "' twice";
    for (std::size_t c = 0; c < rows[0].size(); ++c) out[key][rows[0][c]] = rows[r].at(c);
  }
  return out;
}

class Reference : public ::testing::TestWithParam<Case> {};

TEST_P(Reference, EveryValueMatchesTheIndependentComputation) {
  const Case& c = GetParam();
  const TempDir dir("gesturelab_reference");
  const std::string db = dir.file(c.name + ".sqlite");
  testing::makeDatabase(db,
                        base::readFile(sourcePath("tests/analysis/fixtures/reference/" + c.sql)));
  AnalysisOptions options;
  options.include_incomplete = c.include_incomplete;
  options.max_failed_checks = c.max_failed_checks;
  options.bootstrap_resamples = 0;
  const StudyData data = readStudy(db);
  const Analysis a = analyze(data, options);
  std::map<std::string, Table> outputs = {
      {"recognition.csv", index("recognition.csv", recognitionCsv(a))},
      {"confusion.csv", index("confusion.csv", confusionCsv(a))},
      {"agreement.csv", index("agreement.csv", agreementCsv(a))},
      {"recognition_by_utterance.csv",
       index("recognition_by_utterance.csv", splitCsv(a, "utterance"))},
      {"recognition_by_direction.csv",
       index("recognition_by_direction.csv", splitCsv(a, "direction"))},
      {"participants.csv", index("participants.csv", participantsCsv(a))},
      {"ranking.csv", index("ranking.csv", rankingCsv(a))},
      {"ranking_tests.csv", index("ranking_tests.csv", rankingTestsCsv(a))},
      {"ranking_posthoc.csv", index("ranking_posthoc.csv", rankingPosthocCsv(a))},
  };
  const auto expected = parseCsv(
      base::readFile(sourcePath("tests/analysis/fixtures/reference/" + c.name + ".expected.csv")));
  ASSERT_GT(expected.size(), 100u);
  int compared = 0;
  for (std::size_t r = 2; r < expected.size(); ++r) {  // a comment line, then the header
    const auto& e = expected[r];
    ASSERT_EQ(e.size(), 4u) << "expected line " << r + 1;
    const std::string where = e[0] + " [" + e[1] + "] " + e[2];
    const Table& t = outputs.at(e[0]);
    ASSERT_TRUE(t.contains(e[1])) << where << ": no such row";
    ASSERT_TRUE(t.at(e[1]).contains(e[2])) << where << ": no such column";
    const std::string& actual = t.at(e[1]).at(e[2]);
    const std::string& want = e[3];
    char* end = nullptr;
    const double w = std::strtod(want.c_str(), &end);
    if (want == "NA" || end != want.c_str() + want.size() || want.empty()) {
      EXPECT_EQ(actual, want) << where;
    } else {
      ASSERT_NE(actual, "NA") << where << ": expected " << want;
      const double v = std::stod(actual);
      EXPECT_NEAR(v, w, 1e-9 * std::max(1.0, std::abs(w))) << where;
    }
    ++compared;
  }
  // Every row of the expected tables is there and no more: the same number of rows per file.
  std::map<std::string, std::set<std::string>> expected_keys;
  for (std::size_t r = 2; r < expected.size(); ++r)
    expected_keys[expected[r][0]].insert(expected[r][1]);
  for (const auto& [file, keys] : expected_keys)
    EXPECT_EQ(outputs.at(file).size(), keys.size()) << file << " has extra rows";
  EXPECT_GT(compared, 500);
}

INSTANTIATE_TEST_SUITE_P(Fixtures, Reference, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

// The cases themselves hold what they claim (so that a regenerated fixture cannot quietly lose
// the case it is there for).
TEST(ReferenceCases, CoverTheirEdgeCases) {
  const TempDir dir("gesturelab_reference");
  const auto load = [&](const std::string& sql) {
    const std::string db = dir.file(sql + ".sqlite");
    testing::makeDatabase(db,
                          base::readFile(sourcePath("tests/analysis/fixtures/reference/" + sql)));
    return readStudy(db);
  };
  AnalysisOptions options;
  options.bootstrap_resamples = 0;
  const Analysis mixed = analyze(load("mixed.sql"), options);
  EXPECT_EQ(mixed.recognition[0].n, 0) << "Overall Activation has no responses";
  EXPECT_EQ(mixed.included_participants, 3u);
  EXPECT_EQ(mixed.participants[2].exclusion, "incomplete");
  EXPECT_EQ(mixed.participants[3].exclusion, "2 attention checks failed (more than 1)");
  EXPECT_EQ(mixed.participants[4].attention_failed, 1);
  EXPECT_TRUE(mixed.participants[4].included);
  EXPECT_EQ(mixed.ranking_tests[2].m, 0u) << "no sluggish rankings";
  std::set<std::string> utterances;
  for (const SplitRow& r : mixed.by_utterance) utterances.insert(r.group);
  EXPECT_EQ(utterances, (std::set<std::string>{"gurley_brown", "short_offer", "u2"}));
  const Analysis single = analyze(load("single.sql"), options);
  EXPECT_EQ(single.recognition[6].dimension_rate, 1.0);
  EXPECT_EQ(single.recognition[6].direction_rate, 1.0);
  EXPECT_EQ(single.practice_responses, 1);
  EXPECT_EQ(single.participants.size(), 1u);
  const Analysis wrong = analyze(load("allwrong.sql"), options);
  EXPECT_EQ(wrong.recognition[6].dimension_correct, 0);
  EXPECT_TRUE(std::isnan(wrong.recognition[6].direction_rate));
  EXPECT_FALSE(wrong.ranking_tests[0].pl_mle_exists);
}

}  // namespace
}  // namespace gesturelab::analysis
