// The study database writer (study/store.h) and the simulated participants (study/simulate.h):
// the schema and connection settings, refusals, duplicates, transactions; the simulation of a
// definition over a set (the server's trials per participant, the set's pairs, models, the
// design's errors, ended sessions), its determinism and calibration; and the contract with the
// analysis reader.
#include "study/store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "analysis/database.h"
#include "analysis/report_csv.h"
#include "analysis/tables.h"
#include "base/file_io.h"
#include "study/error.h"
#include "study/runner_db.h"
#include "study/simulate.h"
#include "study/study_set.h"
#include "study_fixture.h"
#include "temp_dir.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;
using testing::sha256;
using testing::TempDir;

// One value of a query on the database (opened read-only).
std::string query(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* s = nullptr;
  std::string out = "<error>";
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK) {
    out = sqlite3_step(s) == SQLITE_ROW && sqlite3_column_text(s, 0) != nullptr
              ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0))
              : "";
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

void fill(Store& store) {
  store.addParticipant({"p1", "EXT", 7, "2026-12-16T08:00:00Z", {}});
  store.addTrial(
      {"p1", 0, "forced_choice", {"u-neutral", "u-spc-increase"}, "spc", "increase", {}});
  store.addTrial({"p1", 1, "attention", {"u-neutral", "u-tmp-increase"}, "tmp", "increase", {}});
  store.addStimulus({"u-neutral", "clip", "gurley_brown", "neutral", {}, {}, {}, {}, {}});
}

TEST(Store, CreatesTheDocumentedSchemaInWalMode) {
  const TempDir dir("gesturelab_store");
  const std::string db = dir.file("s.sqlite");
  {
    Store store = Store::create(db);
    fill(store);
    EXPECT_EQ(query(db, "PRAGMA journal_mode"), "wal");
  }
  EXPECT_EQ(query(db, "PRAGMA user_version"), std::to_string(kSchemaVersion));
  // Every documented column, in the documented order.
  EXPECT_EQ(query(db, "SELECT group_concat(name, ',') FROM pragma_table_info('participants')"),
            "id,external_id,seed,created_at,completed_at");
  EXPECT_EQ(query(db, "SELECT group_concat(name, ',') FROM pragma_table_info('trials')"),
            "participant_id,idx,kind,stimulus_ids,correct_dimension,correct_direction,intent");
  EXPECT_EQ(query(db, "SELECT group_concat(name, ',') FROM pragma_table_info('responses')"),
            "participant_id,trial_idx,answered_at,rt_ms,dimension,direction,ranking,plays,"
            "attention_passed");
  EXPECT_EQ(query(db, "SELECT stimulus_ids FROM trials WHERE idx = 0"),
            "[\"u-neutral\",\"u-spc-increase\"]");
}

TEST(Store, RefusesAnExistingFileAndLeavesItAlone) {
  const TempDir dir("gesturelab_store");
  const std::string db = dir.file("s.sqlite");
  base::writeFileAtomic(db, "precious");
  EXPECT_THROW(
      {
        try {
          Store::create(db);
        } catch (const StudyError& e) {
          EXPECT_EQ(std::string(e.what()),
                    db + ": exists already; refusing to overwrite a study database");
          throw;
        }
      },
      StudyError);
  EXPECT_EQ(base::readFile(db), "precious");
  testing::writeSet(dir.file("set"));
  SimulationOptions so;
  so.participants = 2;
  EXPECT_THROW(simulate(db, loadSimulatedStudy("", dir.file("set")), so), StudyError);
  EXPECT_EQ(base::readFile(db), "precious");
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.sqlite", "set"}));
}

TEST(Store, OneResponsePerTrialAndConstraintsNameTheRow) {
  const TempDir dir("gesturelab_store");
  const std::string db = dir.file("s.sqlite");
  Store store = Store::create(db);
  fill(store);
  ResponseRow r{"p1", 0, "2026-12-16T08:01:00Z", 20000, "spc", "increase", {}, 2, {}};
  EXPECT_EQ(store.addResponse(r), Store::Insert::kInserted);
  r.dimension = "tmp";
  EXPECT_EQ(store.addResponse(r), Store::Insert::kDuplicate);
  EXPECT_EQ(query(db, "SELECT count(*) || dimension FROM responses"), "1spc");
  // A response to a trial that does not exist (foreign keys are on).
  ResponseRow orphan = r;
  orphan.trial_idx = 9;
  try {
    store.addResponse(orphan);
    ADD_FAILURE() << "no error for a response without its trial";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find("responses (participant_id='p1', trial_idx=9)"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(store.addTrial({"p1", 5, "survey", {}, {}, {}, {}}), StudyError);
  EXPECT_THROW(store.addTrial({"p1", 5, "forced_choice", {}, "speed", {}, {}}), StudyError);
  EXPECT_THROW(store.addParticipant({"p1", {}, {}, "2026-12-16T08:00:00Z", {}}), StudyError);
  EXPECT_THROW(store.setCompleted("nobody", "2026-12-16T09:00:00Z"), StudyError);
  // A transaction that throws leaves nothing.
  EXPECT_THROW(store.transaction([&] {
    store.addParticipant({"p2", {}, {}, "2026-12-16T08:00:00Z", {}});
    throw std::runtime_error("abandoned");
  }),
               std::runtime_error);
  EXPECT_EQ(query(db, "SELECT count(*) FROM participants"), "1");
}

TEST(Store, OpenRefusesAnotherSchemaVersion) {
  const TempDir dir("gesturelab_store");
  const std::string db = dir.file("s.sqlite");
  Store::create(db);
  EXPECT_NO_THROW(Store::open(db));
  testing::makeDatabase(dir.file("old.sqlite"), "CREATE TABLE participants(id TEXT);");
  EXPECT_THROW(Store::open(dir.file("old.sqlite")), StudyError);
}

// What the store writes is what the analysis reads (the schema is their contract).
TEST(Store, TheAnalysisReadsWhatTheStoreWrites) {
  const TempDir dir("gesturelab_store");
  const std::string db = dir.file("s.sqlite");
  {
    Store store = Store::create(db);
    fill(store);
    store.addResponse({"p1", 0, "2026-12-16T08:01:00Z", 20000, "spc", "decrease", {}, 3, {}});
    store.addResponse({"p1", 1, "2026-12-16T08:02:00Z", 20000, "spc", "increase", {}, 2, false});
    store.setCompleted("p1", "2026-12-16T08:05:00Z");
  }
  const analysis::StudyData data = analysis::readStudy(db);
  EXPECT_EQ(data.schema_version, kSchemaVersion);
  ASSERT_EQ(data.responses.size(), 2u);
  EXPECT_EQ(data.trials[0].utterance, "gurley_brown");
  EXPECT_EQ(data.responses[1].attention_passed, std::optional<bool>(false));
  EXPECT_EQ(data.participants[0].completed_at, "2026-12-16T08:05:00Z");
}

// A small set (two utterances, three dimensions, two intents: 12 pairs, 4 ranking groups) and a
// definition over it, written into `dir`.
struct SmallStudy {
  std::string set_dir, definition;
};
SmallStudy smallStudy(const TempDir& dir, const std::string& body,
                      const testing::SetSpec& spec = {}) {
  SmallStudy s{dir.file("set"), dir.file("study.xml")};
  testing::writeSet(s.set_dir, spec);
  base::writeFileAtomic(s.definition, "<study name=\"small\">" + body + "</study>\n");
  return s;
}
constexpr const char* kTwoLists =
    "<practice trials=\"1\"/><forced-choice lists=\"2\"><attention-checks count=\"1\"/>"
    "</forced-choice><ranking/>";

// The paper's design (stimuli/sets/paper.xml's utterances, dimensions and intents) under the
// shipped paper.xml definition: 3 lists of 12 pairs, 2 practice trials, 2 checks, 9 groups.
SimulatedStudy paperStudy(const TempDir& dir) {
  testing::writeSet(dir.file("paper"), testing::paperDesignSpec());
  return loadSimulatedStudy(testing::sourcePath("study/studies/paper.xml"), dir.file("paper"));
}

// Each participant's trials are exactly the server's: planTrials(design, list, seed) for the
// list recorded in their session and the seed in participants.seed; every clip of the set is
// shown, nothing outside it, and each participant gets the counts the definition asks for.
TEST(Simulate, EachParticipantGetsTheServersTrialsOfTheDefinition) {
  const TempDir dir("gesturelab_sim");
  const SmallStudy files = smallStudy(dir, kTwoLists);
  const SimulatedStudy study = loadSimulatedStudy(files.definition, files.set_dir);
  ASSERT_EQ(study.design.pairs.size(), 12u);
  ASSERT_EQ(study.design.lists, 2);
  const std::string db = dir.file("s.sqlite");
  SimulationOptions so;
  so.participants = 10;
  so.seed = 5;
  const SimulationSummary sum = simulate(db, study, so);
  EXPECT_EQ(sum.participants, 10);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"s.sqlite", "set", "study.xml"}))
      << "no temporary left";

  RunnerDb rdb = RunnerDb::open(db);
  const std::vector<SessionRow> sessions = rdb.sessions();
  const std::vector<ParticipantRow> participants = rdb.participants();
  const std::vector<TrialRow> trials = rdb.trials();
  ASSERT_EQ(sessions.size(), 10u);
  ASSERT_EQ(participants.size(), 10u);
  std::map<std::string, std::vector<const TrialRow*>> by_participant;
  for (const TrialRow& t : trials) by_participant[t.participant_id].push_back(&t);
  std::map<std::int64_t, int> per_list;
  std::set<std::string> shown;
  for (const ParticipantRow& p : participants) {
    const auto s = std::find_if(sessions.begin(), sessions.end(),
                                [&](const SessionRow& r) { return r.participant_id == p.id; });
    ASSERT_NE(s, sessions.end()) << p.id;
    ++per_list[s->list];
    const std::vector<PlannedTrial> plan =
        planTrials(study.design, static_cast<int>(s->list), static_cast<std::uint64_t>(*p.seed));
    const std::vector<const TrialRow*>& got = by_participant[p.id];
    ASSERT_EQ(got.size(), plan.size()) << p.id;
    std::map<std::string, int> kinds;
    for (std::size_t k = 0; k < plan.size(); ++k) {
      EXPECT_EQ(got[k]->idx, static_cast<std::int64_t>(k));
      EXPECT_EQ(got[k]->kind, plan[k].kind) << p.id << " trial " << k;
      EXPECT_EQ(got[k]->stimulus_ids, plan[k].stimulus_ids) << p.id << " trial " << k;
      EXPECT_EQ(got[k]->correct_dimension, plan[k].correct_dimension);
      EXPECT_EQ(got[k]->correct_direction, plan[k].correct_direction);
      EXPECT_EQ(got[k]->intent, plan[k].intent);
      ++kinds[got[k]->kind];
      for (const std::string& id : got[k]->stimulus_ids) {
        ASSERT_EQ(study.set.by_id.count(id), 1u) << id << " is not in the set";
        shown.insert(id);
      }
      if (got[k]->kind == "forced_choice") {
        // A pair of the set: its utterance's neutral clip and a modified clip whose change the
        // trial records.
        const SetEntry& a = study.set.entry(got[k]->stimulus_ids.at(0));
        const SetEntry& b = study.set.entry(got[k]->stimulus_ids.at(1));
        const SetEntry& modified = a.role == "neutral" ? b : a;
        EXPECT_EQ((a.role == "neutral") + (b.role == "neutral"), 1);
        EXPECT_EQ(a.utterance, b.utterance);
        EXPECT_EQ(got[k]->correct_dimension, modified.dimension);
      }
    }
    // What the definition asks for: one practice trial, a list's 6 pairs, one check, every
    // ranking group.
    EXPECT_EQ(kinds["practice"], 1) << p.id;
    EXPECT_EQ(kinds["forced_choice"], 6) << p.id;
    EXPECT_EQ(kinds["attention"], 1) << p.id;
    EXPECT_EQ(kinds["ranking"], 4) << p.id;
  }
  EXPECT_EQ(per_list.size(), 2u) << "both lists dealt";
  // Every clip of the set is shown to somebody (the two lists hold every pair).
  std::set<std::string> clips;
  for (const SetEntry& e : study.set.entries) clips.insert(e.id);
  EXPECT_EQ(shown, clips);
  // The stimuli table is the set, the definition is recorded as the server records it.
  EXPECT_EQ(query(db, "SELECT count(*) FROM stimuli"), std::to_string(study.set.entries.size()));
  EXPECT_EQ(rdb.info("definition_name"), std::optional<std::string>("small"));
  EXPECT_EQ(rdb.info("definition"), std::optional<std::string>(study.definition.canonicalJson()));
  // Responses: the answers stop at the end of the plan, a participant's first unanswered
  // trial, or the ending check; completed participants answered every trial.
  for (const ParticipantRow& p : participants) {
    if (p.completed_at) {
      EXPECT_EQ(query(db, "SELECT count(*) FROM responses WHERE participant_id = '" + p.id + "'"),
                std::to_string(by_participant[p.id].size()));
    }
  }
}

// Milliseconds since the epoch of a "YYYY-MM-DDTHH:MM:SS.mmmZ" timestamp.
std::int64_t epochMs(const std::string& iso) {
  std::tm t{};
  int ms = 0;
  std::sscanf(iso.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &t.tm_year, &t.tm_mon, &t.tm_mday, &t.tm_hour,
              &t.tm_min, &t.tm_sec, &ms);
  t.tm_year -= 1900;
  t.tm_mon -= 1;
  return static_cast<std::int64_t>(timegm(&t)) * 1000 + ms;
}

// The list each participant got is the server's for their arrival: the least-filled list over
// the slots held then (docs/study-runner.md, "Slot hold"), recomputed here from the database's
// own times: a completed session holds its slot, an unfinished one until the hold time has
// passed since its last answer (or its start), an ended one none.
TEST(Simulate, ListsAreTheServersLeastFilledOverHeldSlots) {
  const TempDir dir("gesturelab_sim");
  const SmallStudy files =
      smallStudy(dir,
                 "<forced-choice lists=\"3\"><attention-checks count=\"1\" max-failures=\"1\"/>"
                 "</forced-choice><slot-hold minutes=\"40\"/>",
                 [] {
                   testing::SetSpec spec;
                   spec.intents = {};
                   return spec;
                 }());
  const SimulatedStudy study = loadSimulatedStudy(files.definition, files.set_dir);
  ASSERT_EQ(study.design.lists, 3);
  const std::string db = dir.file("s.sqlite");
  SimulationOptions so;
  so.participants = 150;
  so.seed = 12;
  const SimulationSummary sum = simulate(db, study, so);
  // Enough sessions that do not complete (5% stop, 3% fail their one check) to matter.
  ASSERT_GE(sum.participants - sum.completed, 5);
  RunnerDb rdb = RunnerDb::open(db);
  std::map<std::string, std::int64_t> list;
  for (const SessionRow& s : rdb.sessions()) list[s.participant_id] = s.list;
  std::map<std::string, std::vector<std::int64_t>> answers;
  for (const ResponseRow& r : rdb.responses())
    answers[r.participant_id].push_back(epochMs(r.answered_at));
  std::map<std::string, std::int64_t> ended;
  for (const SessionEndRow& e : rdb.sessionEnds()) ended[e.participant_id] = epochMs(e.ended_at);
  const std::vector<ParticipantRow> participants = rdb.participants();  // in id order: arrival
  const std::int64_t hold_ms = 40 * 60000;
  int not_round_robin = 0;
  for (std::size_t i = 0; i < participants.size(); ++i) {
    const std::int64_t now = epochMs(participants[i].created_at);
    std::vector<int> held(3, 0);
    for (std::size_t j = 0; j < i; ++j) {
      const ParticipantRow& p = participants[j];
      const bool completed = p.completed_at && epochMs(*p.completed_at) <= now;
      const bool is_ended = ended.count(p.id) && ended.at(p.id) <= now;
      std::int64_t last = epochMs(p.created_at);
      for (std::int64_t a : answers[p.id])
        if (a <= now) last = std::max(last, a);
      if (completed || (!is_ended && now - last < hold_ms)) ++held[list.at(p.id)];
    }
    EXPECT_EQ(list.at(participants[i].id), leastFilledList(held)) << participants[i].id;
    not_round_robin += list.at(participants[i].id) != static_cast<std::int64_t>(i % 3);
  }
  EXPECT_GT(not_round_robin, 0) << "the ended and abandoned sessions change the dealing";
}

// `gesturelab analyze` reads it as a database of the server: the recognition table has
// responses for the set's dimensions only, the splits are the set's utterances and intents,
// and the expectations are over the design's dimensions.
TEST(Simulate, TheAnalysisSeesTheSetsDimensionsUtterancesAndIntents) {
  const TempDir dir("gesturelab_sim");
  const SmallStudy files = smallStudy(dir, kTwoLists);
  const SimulatedStudy study = loadSimulatedStudy(files.definition, files.set_dir);
  SimulationOptions so;
  so.participants = 20;
  so.seed = 9;
  simulate(dir.file("s.sqlite"), study, so);
  const analysis::StudyData data = analysis::readStudy(dir.file("s.sqlite"));
  analysis::AnalysisOptions ao;
  ao.bootstrap_resamples = 0;
  const analysis::Analysis a = analysis::analyze(data, ao);
  std::set<std::string> answered;
  for (const analysis::RecognitionRow& r : a.recognition)
    if (r.n > 0 && r.dimension != "all") answered.insert(r.dimension);
  EXPECT_EQ(answered, (std::set<std::string>{"spc", "tmp", "pwr"}));
  std::set<std::string> utterances;
  for (const analysis::SplitRow& r : a.by_utterance) utterances.insert(r.group);
  EXPECT_EQ(utterances, (std::set<std::string>{"u1", "u2"}));
  std::set<std::string> intents;
  for (const analysis::RankingRow& r : a.ranking)
    if (r.n > 0)
      intents.insert(std::string(analysis::kIntentNames[static_cast<std::size_t>(r.intent)]));
  EXPECT_EQ(intents, (std::set<std::string>{"abrupt", "sluggish"}));
  std::vector<std::string> expected;
  for (const auto& e : data.expectations) expected.push_back(e.dimension);
  EXPECT_EQ(expected, (std::vector<std::string>{"spc", "tmp", "pwr", "all"}));
  // Three dimensions with equal pairs: "all" is the mean of their published rates.
  EXPECT_NEAR(data.expectations.back().rate, (0.726 + 0.738 + 0.323) / 3, 1e-12);
  EXPECT_EQ(data.ranking_expectations.size(), 8u) << "two intents x four roles";
}

// A set of both expressivity models: every stimuli row carries its model, no trial mixes them,
// and the analysis splits by model.
TEST(Simulate, ASetOfTwoModelsKeepsEachTrialsModel) {
  const TempDir dir("gesturelab_sim");
  testing::SetSpec spec;
  spec.models = {"paper2005", "gesturelab"};
  const SmallStudy files = smallStudy(dir, kTwoLists, spec);
  const SimulatedStudy study = loadSimulatedStudy(files.definition, files.set_dir);
  SimulationOptions so;
  so.participants = 8;
  so.seed = 2;
  simulate(dir.file("s.sqlite"), study, so);
  const std::string db = dir.file("s.sqlite");
  EXPECT_EQ(query(db, "SELECT count(*) FROM stimuli WHERE model IS NULL"), "0");
  EXPECT_EQ(query(db, "SELECT count(*) FROM stimuli WHERE id NOT LIKE model || '-%'"), "0");
  EXPECT_EQ(query(db,
                  "SELECT group_concat(DISTINCT model) FROM (SELECT model FROM stimuli "
                  "ORDER BY model)"),
            "gesturelab,paper2005");
  RunnerDb rdb = RunnerDb::open(db);
  for (const TrialRow& t : rdb.trials()) {
    std::set<std::string> models;
    for (const std::string& id : t.stimulus_ids) models.insert(study.set.entry(id).model);
    EXPECT_EQ(models.size(), 1u) << t.participant_id << " trial " << t.idx;
  }
  analysis::AnalysisOptions ao;
  ao.bootstrap_resamples = 0;
  const analysis::Analysis a = analysis::analyze(analysis::readStudy(db), ao);
  EXPECT_EQ(a.by_model.size(), 2u);
}

// A definition the set cannot satisfy: the design's error, naming the definition's line, and no
// database.
TEST(Simulate, ADefinitionTheSetCannotSatisfyIsRefused) {
  const TempDir dir("gesturelab_sim");
  const SmallStudy files = smallStudy(dir, "<forced-choice trials=\"5\"/>");
  try {
    loadSimulatedStudy(files.definition, files.set_dir);
    ADD_FAILURE() << "no error for 5 trials of 12 pairs";
  } catch (const StudyError& e) {
    EXPECT_NE(std::string(e.what()).find(files.definition + ":1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadSimulatedStudy("", ""), StudyError) << "no set at all";
  EXPECT_THROW(loadSimulatedStudy("", dir.file("nowhere")), StudyError) << "no manifest";
}

TEST(Simulate, SameSeedSameStudyOtherSeedAnother) {
  const TempDir dir("gesturelab_sim");
  const SmallStudy files = smallStudy(dir, kTwoLists);
  const SimulatedStudy study = loadSimulatedStudy(files.definition, files.set_dir);
  SimulationOptions so;
  so.participants = 8;
  so.seed = 42;
  simulate(dir.file("a.sqlite"), study, so);
  simulate(dir.file("b.sqlite"), study, so);
  so.seed = 43;
  simulate(dir.file("c.sqlite"), study, so);
  const auto dump = [&](const std::string& name) {
    const analysis::StudyData d = analysis::readStudy(dir.file(name));
    return analysis::responsesLongCsv(d, analysis::analyze(d, {}));
  };
  EXPECT_EQ(dump("a.sqlite"), dump("b.sqlite"));
  EXPECT_NE(dump("a.sqlite"), dump("c.sqlite"));
  EXPECT_EQ(sha256(dir.file("a.sqlite")), sha256(dir.file("b.sqlite")));
}

// The observer's expectations are its model's, and a large simulated study of the paper's design
// recovers them.
TEST(Simulate, ObservedRatesMatchTheObserversExpectation) {
  const Observer& o = paperObserver();
  for (const auto& row : o.confusion) {
    double sum = 0;
    for (double p : row) sum += p;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  const std::vector<ExpectationRow> e = expectedRecognition(o);
  EXPECT_NEAR(e.back().expected_rate, 0.413, 1e-12) << "the paper's overall rate";
  for (const RankingExpectationRow& r : expectedRanking(o)) EXPECT_GT(r.worth, 0);
  std::map<std::string, double> first_sum, rank_sum;
  for (const RankingExpectationRow& r : expectedRanking(o)) {
    first_sum[r.intent] += r.expected_first_share;
    rank_sum[r.intent] += r.expected_mean_rank;
  }
  for (const auto& [intent, s] : first_sum) EXPECT_NEAR(s, 1.0, 1e-12) << intent;
  for (const auto& [intent, s] : rank_sum) EXPECT_NEAR(s, 10.0, 1e-12) << intent;
  // Unequal trials weight "all".
  EXPECT_NEAR(expectedRecognition(o, {0, 1, 3, 0, 0, 0}).back().expected_rate,
              (0.726 + 3 * 0.738) / 4, 1e-12);

  const TempDir dir("gesturelab_sim");
  const SimulatedStudy study = paperStudy(dir);
  EXPECT_EQ(pairsPerDimension(study.design), (std::array<int, 6>{6, 6, 6, 6, 6, 6}));
  SimulationOptions so;
  so.participants = 600;
  so.seed = 3;
  simulate(dir.file("s.sqlite"), study, so);
  analysis::AnalysisOptions ao;
  ao.bootstrap_resamples = 0;
  ao.include_incomplete = true;
  ao.max_failed_checks = 2;
  const analysis::StudyData data = analysis::readStudy(dir.file("s.sqlite"));
  ASSERT_EQ(data.expectations.size(), 7u);
  EXPECT_NEAR(data.expectations.back().rate, 0.413, 1e-12) << "equal pairs per dimension";
  const analysis::Analysis a = analysis::analyze(data, ao);
  for (std::size_t d = 0; d < e.size(); ++d) {
    const analysis::RecognitionRow& r = a.recognition[d];
    ASSERT_EQ(r.dimension, e[d].dimension);
    const double se = std::sqrt(e[d].expected_rate * (1 - e[d].expected_rate) / r.n);
    EXPECT_NEAR(r.dimension_rate, e[d].expected_rate, 4 * se) << r.dimension;
  }
  // Repetition is taken for Power more often than for itself; Fluidity and Power keep their
  // correct answer the most frequent (§6).
  EXPECT_GT(a.confusion.count(5, 4), a.confusion.count(5, 5));
  for (int d : {3, 4}) {
    for (int j = 0; j < 6; ++j) {
      if (j != d) {
        EXPECT_GT(a.confusion.count(d, d), a.confusion.count(d, j)) << d << "," << j;
      }
    }
  }
  // Abrupt: strong ahead of neutral and inconsistent on mean rank.
  EXPECT_LT(a.ranking[1].mean_rank, a.ranking[0].mean_rank);
  EXPECT_LT(a.ranking[1].mean_rank, a.ranking[3].mean_rank);
}

// Failed attention checks end a session as the server ends it: a session_ends row at the
// failing answer, no later response, no completion.
TEST(Simulate, FailedChecksEndTheSessionAsTheServerDoes) {
  const TempDir dir("gesturelab_sim");
  const SimulatedStudy study = paperStudy(dir);
  SimulationOptions so;
  so.participants = 600;
  so.seed = 4;
  const SimulationSummary sum = simulate(dir.file("s.sqlite"), study, so);
  const std::string db = dir.file("s.sqlite");
  // P(both checks failed) = 0.03^2: a few of 600, when any.
  EXPECT_EQ(query(db, "SELECT count(*) FROM session_ends"), std::to_string(sum.attention_ended));
  EXPECT_EQ(query(db,
                  "SELECT count(*) FROM session_ends e JOIN participants p ON p.id = "
                  "e.participant_id WHERE p.completed_at IS NOT NULL"),
            "0");
  EXPECT_EQ(query(db,
                  "SELECT count(*) FROM session_ends e JOIN responses r USING "
                  "(participant_id) WHERE r.answered_at > e.ended_at"),
            "0")
      << "no answer after the end";
  EXPECT_EQ(query(db,
                  "SELECT count(*) FROM session_ends e WHERE (SELECT count(*) FROM "
                  "responses r WHERE r.participant_id = e.participant_id AND "
                  "r.attention_passed = 0) != 2"),
            "0")
      << "ended at the second failure";
  EXPECT_EQ(query(db,
                  "SELECT count(*) FROM responses r JOIN trials t ON t.participant_id = "
                  "r.participant_id AND t.idx = r.trial_idx WHERE t.kind = 'attention' AND "
                  "r.attention_passed = (r.dimension = t.correct_dimension AND r.direction = "
                  "t.correct_direction)"),
            query(db, "SELECT count(*) FROM responses WHERE attention_passed IS NOT NULL"))
      << "attention_passed is the server's judgement";
  EXPECT_EQ(sum.completed, std::stoi(query(db,
                                           "SELECT count(*) FROM participants WHERE "
                                           "completed_at IS NOT NULL")));
}

TEST(Simulate, RejectsBadOptions) {
  const TempDir dir("gesturelab_sim");
  const SmallStudy files = smallStudy(dir, kTwoLists);
  const SimulatedStudy study = loadSimulatedStudy(files.definition, files.set_dir);
  SimulationOptions so;
  so.participants = 0;
  EXPECT_THROW(simulate(dir.file("s.sqlite"), study, so), StudyError);
  so.participants = 2;
  so.observer = "oracle";
  EXPECT_THROW(simulate(dir.file("s.sqlite"), study, so), StudyError);
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"set", "study.xml"}));
}

}  // namespace
}  // namespace gesturelab::study
