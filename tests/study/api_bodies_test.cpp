// The participant API's bodies (study/api_bodies.h) from a participant's state, without a
// server: the trial (clips named only by position and media URL), the done and ended replies,
// the texts put into them, and the labelled examples' choice.
#include "study/api_bodies.h"

#include <gtest/gtest.h>

namespace gesturelab::study {
namespace {

using nlohmann::json;

SetEntry clip(const std::string& id, const std::string& sha_digit) {
  SetEntry e;
  e.id = id;
  e.path = "clips/" + id + ".mp4";
  e.sha256 = std::string(64, sha_digit[0]);
  e.duration = 2.5;
  e.model = "paper2005";
  e.role = "neutral";
  return e;
}

struct Study {
  StudyDefinition def = defaultDefinition(1, "A B&1", "https://x.org/done?cc=CODE");
  StimulusSet set;
  StudyDesign design;
  json texts = nullptr;
  Study() {
    set.entries = {clip("n", "1"), clip("m", "2"), clip("o", "3")};
    for (std::size_t k = 0; k < set.entries.size(); ++k) set.by_id[set.entries[k].id] = k;
    design.blocks = {"forced_choice", "ranking"};
    design.lists = 2;
    design.pairs = {ChoicePair{"u", "spc", "increase", "paper2005", "n", "m"},
                    ChoicePair{"u", "spc", "decrease", "paper2005", "n", "o"}};
  }
};

Participant withTrials(std::vector<std::string> kinds) {
  Participant p;
  p.row.id = "p-1";
  p.row.seed = 42;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    TrialState t;
    t.row.idx = static_cast<std::int64_t>(k);
    t.row.kind = kinds[k];
    t.row.stimulus_ids = {"n", "m"};
    t.ended = {true, false};
    if (kinds[k] == "attention") {
      t.row.correct_dimension = "spc";
      t.row.correct_direction = "increase";
    }
    if (kinds[k] == "ranking") t.row.intent = "abrupt";
    p.trials.push_back(t);
  }
  return p;
}

TEST(ApiBodiesTest, TheTrialNamesClipsByPositionAndMediaUrlOnly) {
  Study s;
  const ApiBodies bodies(s.def, s.set, s.design, s.texts);
  Participant p = withTrials({"practice", "attention", "ranking"});
  p.trials[0].response = ResponseRow{};
  const json t = bodies.trial(p);
  EXPECT_EQ(t["index"], 1);
  EXPECT_EQ(t["count"], 3);
  EXPECT_EQ(t["practice_count"], 1);
  EXPECT_EQ(t["kind"], "attention");
  EXPECT_EQ(t["answerable"], false);
  EXPECT_EQ(t["clips"], json::parse(R"([
    {"position": 0, "url": "/media/1111111111111111111111111111111111111111111111111111111111111111.mp4", "duration": 2.5, "ended": true},
    {"position": 1, "url": "/media/2222222222222222222222222222222222222222222222222222222222222222.mp4", "duration": 2.5, "ended": false}])"));
  EXPECT_EQ(t["required"], json({{"dimension", "spc"}, {"direction", "increase"}}));
  // Without the pages' texts the instruction is the plain fallback.
  EXPECT_EQ(t["instruction"],
            "Attention check: for this pair, choose the dimension 'spc' and the direction "
            "'increase'.");
  const std::string sent = t.dump();
  for (const char* hidden : {"\"n\"", "paper2005", "neutral", "clips/"})
    EXPECT_EQ(sent.find(hidden), std::string::npos) << hidden;
}

TEST(ApiBodiesTest, TheRankingQuestionHasTheIntentsWordsEverywhere) {
  Study s;
  s.texts = {{"intents", {{"abrupt", "jerky"}}}};
  const ApiBodies bodies(s.def, s.set, s.design, s.texts);
  EXPECT_EQ(bodies.rankingQuestion("abrupt"),
            "Which performance looks most jerky? Put the most jerky one first.");
  EXPECT_EQ(bodies.rankingQuestion("vigorous"),
            "Which performance looks most vigorous? Put the most vigorous one first.");
  Participant p = withTrials({"ranking"});
  EXPECT_EQ(bodies.trial(p)["question"], bodies.rankingQuestion("abrupt"));
  EXPECT_EQ(bodies.trial(p)["intent"], "abrupt");
}

TEST(ApiBodiesTest, DoneCarriesTheCodeAndItsRedirectEndedNeither) {
  Study s;
  const ApiBodies bodies(s.def, s.set, s.design, s.texts);
  Participant p = withTrials({"forced_choice"});
  p.trials[0].response = ResponseRow{};
  EXPECT_EQ(bodies.trial(p), bodies.done(p));
  const json done = bodies.done(p);
  EXPECT_EQ(done["done"], true);
  EXPECT_EQ(done["completion_code"], "A B&1");
  EXPECT_EQ(done["redirect"], "https://x.org/done?cc=A%20B%261");
  EXPECT_EQ(done["questionnaire_items"], json({"age_range", "gender", "agent_experience"}));
  p.ended = "attention_failed";
  p.attention_failed = 2;
  const json ended = bodies.trial(p);
  EXPECT_EQ(ended["ended"], "attention_failed");
  EXPECT_EQ(ended["attention_failed"], 2);
  EXPECT_FALSE(ended.contains("completion_code"));
  EXPECT_FALSE(ended.contains("redirect"));
  EXPECT_EQ(ended["questionnaire_items"], json::array());
}

TEST(ApiBodiesTest, ExamplesComeFromOutsideTheListUnlessNoneIs) {
  Study s;
  const ApiBodies bodies(s.def, s.set, s.design, s.texts);
  Participant p = withTrials({"forced_choice"});
  p.session.list = 0;  // pair 0 is its own, pair 1 the other list's
  const json e = bodies.examples(p)["examples"];
  ASSERT_EQ(e.size(), 1u);  // one per dimension
  EXPECT_EQ(e[0]["direction"], "decrease");
  EXPECT_EQ(e[0]["from_own_list"], false);
  s.design.lists = 1;  // every pair is the list's own
  EXPECT_EQ(bodies.examples(p)["examples"][0]["from_own_list"], true);
  s.def.examples = false;
  EXPECT_EQ(bodies.examples(p), json({{"examples", json::array()}}));
  EXPECT_EQ(bodies.study()["examples"], false);
}

TEST(ApiBodiesTest, AStoredAnswerAsAConflictShowsIt) {
  ResponseRow r;
  r.trial_idx = 3;
  r.answered_at = "2026-01-01T00:00:00.000Z";
  r.ranking = std::vector<std::string>{"strong", "neutral"};
  EXPECT_EQ(ApiBodies::answer(r), json::parse(R"({"trial": 3, "answered_at":
            "2026-01-01T00:00:00.000Z", "ranking": ["strong", "neutral"]})"));
  EXPECT_EQ(percentEncode("a-b_c.d~e f/é"), "a-b_c.d~e%20f%2F%C3%A9");
}

}  // namespace
}  // namespace gesturelab::study
