// The study definition (XML): what a good file resolves to, a table of bad files each refused
// with FILE:LINE and what is wrong, the checks against a set (a block with no trials, more trials
// than pairs, ...), the labelled examples' switch and the ranking question, the built-in
// definitions over sets of their stimulus sets' designs, and the canonical form the database
// records.
#include "study/definition.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "study/error.h"
#include "study/manifest.h"
#include "study/randomise.h"
#include "study/study_set.h"
#include "temp_dir.h"

namespace gesturelab::study {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

StudyDefinition parse(const std::string& body, const std::string& file = "/x/study.xml") {
  return parseDefinition(body, file);
}

TEST(StudyDefinition, AGoodFileResolvesEverySetting) {
  TempDir dir("gesturelab_definition");
  std::ofstream(dir.file("consent-en.json")) << R"({"consent_body": "Short consent."})";
  const std::string xml = R"(<?xml version="1.0"?>
<study version="1" name="pilot-2">
  <stimuli dir="../sets/paper"/>
  <ranking/>
  <practice trials="2" utterance="weekend"/>
  <forced-choice lists="3">
    <attention-checks count="2" max-failures="1"/>
  </forced-choice>
  <texts lang="en" file="consent-en.json"/>
  <texts lang="de"><text key="consent_heading">Bevor Sie beginnen</text></texts>
  <questionnaire items="gender age_range"/>
  <completion code="C0DE-1" redirect="https://example.org/done?c=CODE"/>
  <slot-hold minutes="90.5"/>
</study>
)";
  const std::string file = dir.file("studies/pilot.xml");
  fs::create_directories(dir.file("studies"));
  std::ofstream(file) << xml;
  std::ofstream(dir.file("studies/consent-en.json")) << R"({"consent_body": "Short consent."})";
  const StudyDefinition d = readDefinition(file);
  EXPECT_EQ(d.name, "pilot-2");
  EXPECT_EQ(d.stimuli_dir, (fs::path(dir.file("sets/paper"))).lexically_normal().string());
  EXPECT_EQ(d.blocks, (std::vector<std::string>{"ranking", "forced_choice"}));
  EXPECT_EQ(d.lists, 3);
  EXPECT_FALSE(d.trials);
  EXPECT_EQ(d.practice_trials, 2);
  EXPECT_EQ(d.practice_utterance, "weekend");
  EXPECT_EQ(d.attention_checks, 2);
  EXPECT_EQ(d.max_attention_failures, 1);
  EXPECT_EQ(d.texts.at("en").at("consent_body"), "Short consent.");
  EXPECT_EQ(d.texts.at("de").at("consent_heading"), "Bevor Sie beginnen");
  EXPECT_EQ(d.questionnaire, (std::vector<std::string>{"gender", "age_range"}));
  EXPECT_EQ(d.completion_code, "C0DE-1");
  EXPECT_EQ(d.redirect, "https://example.org/done?c=CODE");
  EXPECT_DOUBLE_EQ(d.slot_hold_minutes, 90.5);
  EXPECT_EQ(d.forced_choice_line, 6);
  EXPECT_EQ(d.attention_line, 7);
}

TEST(StudyDefinition, DefaultsOfAMinimalFile) {
  const StudyDefinition d = parse("<study><forced-choice/></study>");
  EXPECT_EQ(d.blocks, (std::vector<std::string>{"forced_choice"}));
  EXPECT_EQ(d.lists, 1);
  EXPECT_EQ(d.practice_trials, 1);
  EXPECT_EQ(d.attention_checks, 0);
  EXPECT_EQ(d.max_attention_failures, kDefaultMaxAttentionFailures);
  EXPECT_EQ(d.questionnaire.size(), 3u);
  EXPECT_EQ(d.completion_code, "");
  EXPECT_EQ(d.redirect, "https://app.prolific.com/submissions/complete?cc=CODE");
  EXPECT_DOUBLE_EQ(d.slot_hold_minutes, kDefaultSlotHoldMinutes);
  EXPECT_TRUE(d.stimuli_dir.empty());
  // A ranking-only study has no practice (practice trials are pairs).
  EXPECT_EQ(parse("<study><ranking/></study>").practice_trials, 0);
  EXPECT_TRUE(
      parse("<study><ranking/><questionnaire enabled=\"false\"/></study>").questionnaire.empty());
}

struct Bad {
  const char* what;
  std::string xml;
  int line;
  const char* message;  // a part of the error's message
};

TEST(StudyDefinition, BadFilesNameTheLineAndWhatIsWrong) {
  const Bad cases[] = {
      {"malformed XML", "<study>\n<ranking>\n</study>", 3, "mismatch"},
      {"another root", "<set/>", 1, "not <study>"},
      {"unknown element", "<study>\n  <ranking/>\n  <blocks/>\n</study>", 3,
       "unknown element <blocks>"},
      {"unknown attribute", "<study>\n<forced-choice\n lists=\"2\"\n order=\"x\"/>\n</study>", 4,
       "unknown attribute 'order' of <forced-choice>"},
      {"unknown attribute of an empty element", "<study><ranking intent=\"abrupt\"/></study>", 1,
       "it has none"},
      {"version", "<study version=\"2\"><ranking/></study>", 1, "version: 2 is outside 1..1"},
      {"lists not a number", "<study>\n<forced-choice lists=\"two\"/></study>", 2,
       "lists: 'two' is not an integer"},
      {"lists zero", "<study>\n<forced-choice lists=\"0\"/></study>", 2, "lists: 0 is outside"},
      {"lists with a fraction", "<study><forced-choice lists=\"1.5\"/></study>", 1,
       "not an integer"},
      {"practice too many", "<study><forced-choice/>\n<practice trials=\"99\"/></study>", 2,
       "trials: 99 is outside 0..20"},
      {"attention checks without count",
       "<study><forced-choice>\n<attention-checks max-failures=\"1\"/></forced-choice></study>", 2,
       "needs count"},
      {"attention checks zero failures",
       "<study><forced-choice>\n<attention-checks count=\"2\"\n max-failures=\"0\"/>"
       "</forced-choice></study>",
       3, "max-failures: 0 is outside"},
      {"attention checks outside the block",
       "<study><ranking/>\n<attention-checks count=\"1\"/>"
       "</study>",
       2, "unknown element <attention-checks>"},
      {"two forced-choice blocks", "<study><forced-choice/>\n<forced-choice/></study>", 2,
       "<forced-choice> given twice"},
      {"no block", "<study>\n<slot-hold minutes=\"5\"/>\n</study>", 1, "nothing to ask"},
      {"practice without pairs", "<study><ranking/>\n<practice trials=\"1\"/></study>", 2,
       "need a <forced-choice> block"},
      {"slot hold negative", "<study><ranking/>\n<slot-hold minutes=\"-5\"/></study>", 2,
       "minutes: -5 is outside"},
      {"slot hold not a number", "<study><ranking/>\n<slot-hold minutes=\"1h\"/></study>", 2,
       "is not a number"},
      {"slot hold missing", "<study><ranking/>\n<slot-hold/></study>", 2, "needs minutes"},
      {"questionnaire item",
       "<study><ranking/>\n<questionnaire items=\"age_range income\"/>"
       "</study>",
       2, "'income' is not one of"},
      {"questionnaire twice",
       "<study><ranking/>\n<questionnaire items=\"gender gender\"/>"
       "</study>",
       2, "listed twice"},
      {"questionnaire off with items",
       "<study><ranking/>\n<questionnaire enabled=\"false\" items=\"gender\"/></study>", 2,
       "not enabled"},
      {"questionnaire enabled", "<study><ranking/>\n<questionnaire enabled=\"yes\"/></study>", 2,
       "'true' or 'false'"},
      {"completion code", "<study><ranking/>\n<completion code=\"a b\"/></study>", 2,
       "code: letters"},
      {"completion without code",
       "<study><ranking/>\n<completion redirect=\"https://x\"/>"
       "</study>",
       2, "needs code"},
      {"redirect", "<study><ranking/>\n<completion code=\"A\" redirect=\"javascript:x\"/></study>",
       2, "not an http"},
      {"texts key", "<study><ranking/>\n<texts>\n<text key=\"Consent\">x</text></texts></study>", 3,
       "not a text key"},
      {"texts empty",
       "<study><ranking/>\n<texts>\n<text key=\"consent_body\"> </text></texts>"
       "</study>",
       3, "is empty"},
      {"texts twice",
       "<study><ranking/><texts>\n<text key=\"a\">x</text>\n<text key=\"a\">y</text>"
       "</texts></study>",
       3, "given twice"},
      {"texts file missing", "<study><ranking/>\n<texts lang=\"en\" file=\"nope.json\"/></study>",
       2, "cannot read"},
      {"texts lang", "<study><ranking/>\n<texts lang=\"EN_us\"/></study>", 2, "not a language tag"},
      {"stray text", "<study><ranking/>\nhello</study>", 2, "text outside an element"},
      {"trials not a number", "<study><forced-choice trials=\"many\"/></study>", 1,
       "not an integer"},
      {"examples not a boolean", "<study><forced-choice\n lists=\"1\"\n examples=\"off\"/></study>",
       3, "examples: 'true' or 'false', not 'off'"},
      {"examples outside the block", "<study\n examples=\"false\"><ranking/></study>", 2,
       "unknown attribute 'examples' of <study>"},
      // An attribute written twice, on each element that has attributes.
      {"name twice", "<study name=\"a\"\n name=\"b\"><ranking/></study>", 2,
       "duplicate attribute 'name' on <study>"},
      {"lists twice", "<study>\n<forced-choice lists=\"2\" lists=\"3\"/></study>", 2,
       "duplicate attribute 'lists' on <forced-choice>"},
      {"dir twice", "<study><ranking/>\n<stimuli dir=\"a\" dir=\"b\"/></study>", 2,
       "duplicate attribute 'dir' on <stimuli>"},
      {"trials twice", "<study><forced-choice/>\n<practice trials=\"1\" trials=\"2\"/></study>", 2,
       "duplicate attribute 'trials' on <practice>"},
      {"count twice",
       "<study><forced-choice>\n<attention-checks count=\"1\" count=\"2\"/></forced-choice>"
       "</study>",
       2, "duplicate attribute 'count' on <attention-checks>"},
      {"enabled twice",
       "<study><ranking/>\n<questionnaire enabled=\"true\" enabled=\"false\"/></study>", 2,
       "duplicate attribute 'enabled' on <questionnaire>"},
      {"code twice", "<study><ranking/>\n<completion code=\"A\" code=\"B\"/></study>", 2,
       "duplicate attribute 'code' on <completion>"},
      {"minutes twice", "<study><ranking/>\n<slot-hold minutes=\"5\" minutes=\"6\"/></study>", 2,
       "duplicate attribute 'minutes' on <slot-hold>"},
      {"lang twice", "<study><ranking/>\n<texts lang=\"de\" lang=\"fr\"/></study>", 2,
       "duplicate attribute 'lang' on <texts>"},
      {"key twice",
       "<study><ranking/><texts>\n<text key=\"consent_body\" key=\"x\">x</text></texts>"
       "</study>",
       2, "duplicate attribute 'key' on <text>"},
      {"ranking question without its placeholder",
       "<study><ranking/><texts>\n<text key=\"consent_body\">x</text>\n"
       "<text key=\"ranking_question\">Order the clips.</text></texts></study>",
       3, "text key 'ranking_question' has no {intent}"},
      {"ranking question of another language without its placeholder",
       "<study><ranking/>\n<texts lang=\"de\"><text key=\"ranking_question\">Ordnen Sie "
       "{Absicht}.</text></texts></study>",
       2, "has no {intent}"},
  };
  for (const Bad& c : cases) {
    try {
      parse(c.xml);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const StudyError& e) {
      EXPECT_EQ(e.subject(), "/x/study.xml:" + std::to_string(c.line))
          << c.what << ": " << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << c.what << ": " << e.what();
    }
  }
}

// The labelled examples' switch and the ranking question: their defaults (today's behaviour and
// wording), a definition's own, and a ranking question from a text file that lacks {intent}.
TEST(StudyDefinition, ExamplesSwitchAndRankingQuestion) {
  const StudyDefinition plain = parse("<study><forced-choice/><ranking/></study>");
  EXPECT_TRUE(plain.examples);
  EXPECT_TRUE(defaultDefinition(1, "", kDefaultRedirectUrl).examples);
  EXPECT_EQ(plain.rankingQuestion(),
            "Which performance looks most {intent}? Put the most "
            "{intent} one first.");
  EXPECT_EQ(plain.rankingQuestion("de"), kDefaultRankingQuestion);
  EXPECT_TRUE(parse("<study><forced-choice examples=\"true\"/></study>").examples);
  const StudyDefinition d = parse(R"(<study>
  <forced-choice examples="false"/>
  <ranking/>
  <texts lang="en"><text key="ranking_question">
    Order the video clips from the most appropriate to the least appropriate with respect to the
    expressive intent: {intent}.
  </text></texts>
</study>)");
  EXPECT_FALSE(d.examples);
  // The text as written, white space inside it kept, {intent} for the page and the server.
  EXPECT_EQ(d.rankingQuestion("en"),
            "Order the video clips from the most appropriate to the least appropriate with "
            "respect to the\n    expressive intent: {intent}.");
  EXPECT_EQ(d.rankingQuestion("de"), kDefaultRankingQuestion);

  TempDir dir("gesturelab_definition");
  std::ofstream(dir.file("texts.json")) << R"({"ranking_question": "Rank the clips."})";
  const std::string file = dir.file("study.xml");
  std::ofstream(file) << "<study>\n  <ranking/>\n  <texts lang=\"en\"\n    "
                         "file=\"texts.json\"/>\n</study>\n";
  try {
    readDefinition(file);
    FAIL() << "a ranking question without {intent} was accepted";
  } catch (const StudyError& e) {
    EXPECT_EQ(e.subject(), file + ":4") << e.what();  // the file attribute's line
    EXPECT_NE(e.message().find("key 'ranking_question' has no {intent}"), std::string::npos)
        << e.what();
  }
  // The page's own default is the same text, byte for byte.
  std::ifstream page(std::string(GESTURELAB_SOURCE_DIR) + "/study/web/text-en.json");
  std::stringstream text;
  text << page.rdbuf();
  EXPECT_NE(
      text.str().find(std::string("\"ranking_question\": \"") + kDefaultRankingQuestion + "\""),
      std::string::npos);
}

TEST(StudyDefinition, ReadingAMissingFileNamesIt) {
  try {
    readDefinition("/nonexistent/study.xml");
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_EQ(e.subject(), "/nonexistent/study.xml");
  }
}

// The checks against the set: 2 utterances x 3 dimensions x 2 directions = 12 pairs, 4 groups.
TEST(StudyDefinition, CheckedAgainstTheSet) {
  TempDir dir("gesturelab_definition");
  testing::writeSet(dir.path() / "set");
  const StimulusSet set = loadStimulusSet(dir.file("set"));
  TempDir dir2("gesturelab_definition");
  testing::writeSet(dir2.path() / "set", {{"u1"}, {"spc"}, {}, 10});  // 2 pairs, no groups
  const StimulusSet small = loadStimulusSet(dir2.file("set"));
  const Bad cases[] = {
      {"more trials than pairs", "<study>\n<forced-choice trials=\"13\"/></study>", 2,
       "13 trials per participant but the set has only 12 pairs"},
      {"trials that do not divide", "<study>\n<forced-choice trials=\"5\"/></study>", 2,
       "possible: 1, 2, 3, 4, 6, 12"},
      {"lists and trials", "<study>\n<forced-choice lists=\"2\" trials=\"6\"/></study>", 2,
       "not both"},
      {"more lists than pairs", "<study>\n<forced-choice lists=\"13\"/></study>", 2,
       "13 lists but only 12 pairs"},
      {"practice utterance unknown",
       "<study><forced-choice/>\n<practice trials=\"1\" utterance=\"u9\"/></study>", 2,
       "no pair of utterance 'u9'"},
      {"too many practice trials", "<study><forced-choice/>\n<practice trials=\"12\"/></study>", 2,
       "12 practice trials need as many pairs set aside"},
      {"practice beyond the other lists",
       "<study><forced-choice lists=\"2\"/>\n<practice trials=\"7\"/></study>", 2,
       "only 6 pairs lie outside"},
      {"too many attention checks",
       "<study><forced-choice lists=\"4\">\n<attention-checks count=\"4\"/></forced-choice>"
       "</study>",
       2, "a list has only 3 forced-choice trials"},
  };
  for (const Bad& c : cases) {
    try {
      designFromDefinition(set, parse(c.xml));
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const StudyError& e) {
      EXPECT_EQ(e.subject(), "/x/study.xml:" + std::to_string(c.line))
          << c.what << ": " << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << c.what << ": " << e.what();
    }
  }
  // A block that names no trials in this set.
  try {
    designFromDefinition(small, parse("<study><forced-choice/>\n<ranking/></study>"));
    FAIL() << "a ranking block over a set without ranking groups was accepted";
  } catch (const StudyError& e) {
    EXPECT_EQ(e.subject(), "/x/study.xml:2");
    EXPECT_NE(e.message().find("no complete ranking group"), std::string::npos) << e.what();
  }
  try {
    designFromDefinition(
        small,
        parse("<study>\n<forced-choice/>\n<practice trials=\"1\" utterance=\"u1\"/></study>"));
    FAIL() << "a forced-choice block with every pair set aside for practice was accepted";
  } catch (const StudyError& e) {
    EXPECT_EQ(e.subject(), "/x/study.xml:2");
    EXPECT_NE(e.message().find("outside the practice utterance"), std::string::npos) << e.what();
  }
  // trials="6" deals the 12 pairs into 2 lists; the practice utterance's pairs are set aside.
  const StudyDesign d =
      designFromDefinition(set, parse("<study><forced-choice trials=\"6\"/></study>"));
  EXPECT_EQ(d.lists, 2);
  EXPECT_EQ(d.pairs.size(), 12u);
  EXPECT_TRUE(d.practice_pairs.empty());  // two lists: practice from the other list
  const StudyDesign u = designFromDefinition(
      set, parse("<study><forced-choice/><practice trials=\"2\" utterance=\"u2\"/></study>"));
  EXPECT_EQ(u.pairs.size(), 6u);
  EXPECT_EQ(u.practice_pairs.size(), 6u);
  for (const ChoicePair& p : u.practice_pairs) EXPECT_EQ(p.utterance, "u2");
  // Block order as written.
  EXPECT_EQ(designFromDefinition(set, parse("<study><ranking/><forced-choice/></study>")).blocks,
            (std::vector<std::string>{"ranking", "forced_choice"}));
}

// The built-in example definition over a set of the paper's design (the ids stimuli build gives).
TEST(StudyDefinition, TheBuiltInPaperDefinitionFitsThePaperSet) {
  const std::string file = std::string(GESTURELAB_SOURCE_DIR) + "/study/studies/paper.xml";
  const StudyDefinition def = readDefinition(file);
  TempDir dir("gesturelab_definition");
  testing::writeSet(dir.path() / "set", {{"gurley_brown", "weekend", "small_box"},
                                         {"oac", "spc", "tmp", "flt", "pwr", "rep"},
                                         {"abrupt", "vigorous", "sluggish"},
                                         10});
  const StudyDesign d = designFromDefinition(loadStimulusSet(dir.file("set")), def);
  EXPECT_EQ(d.lists, 3);
  EXPECT_EQ(d.pairs.size(), 36u);
  EXPECT_EQ(d.rankings.size(), 9u);
  EXPECT_EQ(d.practice_trials, 2);
  EXPECT_EQ(d.attention_checks, 2);
  const std::vector<PlannedTrial> ts = planTrials(d, 1, 42);
  EXPECT_EQ(ts.size(), 2u + 12 + 2 + 9);
}

// A set of the design a built-in stimulus set file (stimuli/sets/NAME.xml) gives: its utterance
// ids (the files' names), its dimensions and its intents, with the ids stimuli build gives.
testing::SetSpec specOfSetFile(const std::string& name) {
  std::ifstream in(std::string(GESTURELAB_SOURCE_DIR) + "/stimuli/sets/" + name + ".xml");
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  testing::SetSpec spec{{}, {}, {}, 10};
  const auto all = [&](const char* pattern, std::vector<std::string>& out) {
    const std::regex re(pattern);
    for (auto m = std::sregex_iterator(xml.begin(), xml.end(), re); m != std::sregex_iterator();
         ++m)
      out.push_back((*m)[1]);
  };
  all(R"re(<utterance file="[^"]*/([a-z0-9_]+)\.apml")re", spec.utterances);
  all(R"re(<dimension name="([a-z]+)")re", spec.dimensions);
  all(R"re(<intent name="([a-z]+)")re", spec.intents);
  return spec;
}

// The paper's two tests as §6 ran them, each its own study over its own set: forced choice only
// without labelled examples, and ranking only with the section's question.
TEST(StudyDefinition, TheBuiltInTestDefinitionsFitTheirSets) {
  const std::string studies = std::string(GESTURELAB_SOURCE_DIR) + "/study/studies/";
  TempDir dir("gesturelab_definition");

  const testing::SetSpec one = specOfSetFile("paper-test1");
  ASSERT_EQ(one.utterances.size(), 3u);
  ASSERT_EQ(one.dimensions.size(), 6u);
  ASSERT_TRUE(one.intents.empty());
  testing::writeSet(dir.path() / "test1", one);
  const StudyDefinition def1 = readDefinition(studies + "paper-test1.xml");
  EXPECT_EQ(def1.name, "paper-test1");
  EXPECT_EQ(def1.blocks, (std::vector<std::string>{"forced_choice"}));
  EXPECT_FALSE(def1.examples);
  const StudyDesign d1 = designFromDefinition(loadStimulusSet(dir.file("test1")), def1);
  EXPECT_EQ(d1.lists, 3);
  EXPECT_EQ(d1.pairs.size(), 36u);
  EXPECT_TRUE(d1.rankings.empty());
  EXPECT_EQ(d1.practice_trials, 2);
  EXPECT_EQ(d1.attention_checks, 2);
  const std::vector<PlannedTrial> t1 = planTrials(d1, 2, 7);
  EXPECT_EQ(t1.size(), 2u + 12 + 2);
  for (const PlannedTrial& t : t1) EXPECT_NE(t.kind, "ranking");

  const testing::SetSpec two = specOfSetFile("paper-test2");
  ASSERT_EQ(two.utterances.size(), 3u);
  ASSERT_TRUE(two.dimensions.empty());
  ASSERT_EQ(two.intents.size(), 3u);
  testing::writeSet(dir.path() / "test2", two);
  const StudyDefinition def2 = readDefinition(studies + "paper-test2.xml");
  EXPECT_EQ(def2.name, "paper-test2");
  EXPECT_EQ(def2.blocks, (std::vector<std::string>{"ranking"}));
  EXPECT_EQ(def2.rankingQuestion(),
            "Order the video clips from the most appropriate to the least appropriate with "
            "respect to the expressive intent: {intent}.");
  const StudyDesign d2 = designFromDefinition(loadStimulusSet(dir.file("test2")), def2);
  EXPECT_TRUE(d2.pairs.empty());
  EXPECT_EQ(d2.rankings.size(), 9u);
  EXPECT_EQ(d2.practice_trials, 0);
  const std::vector<PlannedTrial> t2 = planTrials(d2, 0, 7);
  EXPECT_EQ(t2.size(), 9u);
  for (const PlannedTrial& t : t2) EXPECT_EQ(t.kind, "ranking");

  // Separate studies: each refuses the other's set (no pair, no ranking group), and their
  // databases record different definitions.
  EXPECT_THROW(designFromDefinition(loadStimulusSet(dir.file("test2")), def1), StudyError);
  EXPECT_THROW(designFromDefinition(loadStimulusSet(dir.file("test1")), def2), StudyError);
  EXPECT_NE(def1.canonicalJson(), def2.canonicalJson());
  // The combined study stays as it was: examples on, today's question.
  const StudyDefinition paper = readDefinition(studies + "paper.xml");
  EXPECT_TRUE(paper.examples);
  EXPECT_EQ(paper.rankingQuestion(), kDefaultRankingQuestion);
}

TEST(StudyDefinition, CanonicalFormChangesWithEverySetting) {
  const StudyDefinition a = parse("<study><forced-choice/><ranking/></study>");
  EXPECT_EQ(a.canonicalJson(),
            parse("<study>\n  <forced-choice/>\n  <ranking/>\n</study>", "/elsewhere/other.xml")
                .canonicalJson());
  for (const char* other :
       {"<study><ranking/><forced-choice/></study>",
        "<study><forced-choice lists=\"2\"/><ranking/></study>",
        "<study><forced-choice/><ranking/><slot-hold minutes=\"30\"/></study>",
        "<study><forced-choice/><ranking/><completion code=\"X\"/></study>",
        "<study><forced-choice examples=\"false\"/><ranking/></study>",
        "<study><forced-choice/><ranking/><texts><text key=\"ranking_question\">"
        "Rank by {intent}.</text></texts></study>"})
    EXPECT_NE(a.canonicalJson(), parse(other).canonicalJson()) << other;
  // The default study of one list is the minimal file with both blocks.
  EXPECT_EQ(defaultDefinition(1, "", kDefaultRedirectUrl).canonicalJson(), a.canonicalJson());
  // Examples on (the default) leave the canonical form as it was before the switch existed, so
  // databases served before keep their definition's SHA-256.
  EXPECT_EQ(parse("<study><forced-choice examples=\"true\"/><ranking/></study>").canonicalJson(),
            a.canonicalJson());
  EXPECT_EQ(a.canonicalJson().find("examples"), std::string::npos);
}

}  // namespace
}  // namespace gesturelab::study
