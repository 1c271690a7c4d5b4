// The set file format (stimuli/set.h): every bad case names its file and line, and none
// expands.
#include "stimuli/set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

#include "stimuli/error.h"
#include "stimuli/expand.h"
#include "tests/stimuli/stimuli_fixture.h"
#include "tests/temp_dir.h"

namespace gesturelab::stimuli {
namespace {

struct BadCase {
  std::string name, text;
  int line;
  std::string message;
};

// Every bad set file fails with file:line and names what is wrong; none expands.
TEST(SetFormat, BadFilesNameTheirLine) {
  const std::vector<BadCase> cases = {
      {"malformed", "<stimulus-set name=\"t\">\n<utterance file=\"x\">\n</stimulus-set>\n", 3,
       "malformed XML"},
      {"unknown dimension",
       setText("  <single-parameter>\n    <dimension name=\"speed\" increase=\"1\"/>\n"
               "  </single-parameter>\n"),
       5, "unknown dimension 'speed'"},
      {"out of range",
       setText("  <single-parameter>\n    <dimension name=\"spc\" increase=\"1.5\"/>\n"
               "  </single-parameter>\n"),
       5, "spc = 1.5 is out of range [-1, 1]"},
      {"neutral out of range", setText("  <neutral oac=\"2\"/>\n" + kSingle), 4,
       "oac = 2 is out of range [0, 1]"},
      {"wrong direction",
       setText("  <neutral spc=\"0.5\"/>\n  <single-parameter>\n"
               "    <dimension name=\"spc\" increase=\"0.2\"/>\n  </single-parameter>\n"),
       6, "increase value 0.2 is not above the neutral spc 0.5"},
      {"duplicate utterance",
       setText("  <utterance file=\"data:utterances/fig2.apml\"/>\n" + kSingle), 4,
       "duplicate utterance id 'fig2' (first at line 3)"},
      {"duplicate dimension",
       setText("  <single-parameter>\n    <dimension name=\"spc\" increase=\"1\"/>\n"
               "    <dimension name=\"spc\" decrease=\"-1\"/>\n  </single-parameter>\n"),
       6, "duplicate dimension 'spc' (first at line 5)"},
      {"duplicate intent",
       setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "  </combined>\n"),
       6, "duplicate intent 'abrupt'"},
      {"unknown element", setText("  <camrea view=\"front\"/>\n" + kSingle), 4,
       "unknown element <camrea>"},
      {"unknown attribute", setText("  <video width=\"320\" hieght=\"240\"/>\n" + kSingle), 4,
       "unknown attribute 'hieght'"},
      {"odd size", setText("  <video width=\"321\"/>\n" + kSingle), 4, "width must be even"},
      {"unknown x264 preset", setText("  <video x264-preset=\"quick\"/>\n" + kSingle), 4,
       "unknown x264 preset 'quick'"},
      {"bad layout",
       setText("  <single-parameter layout=\"stacked\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n"
               "  </single-parameter>\n"),
       4, "unknown pair layout 'stacked'"},
      {"not a latin square",
       setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "    <orders>\n      <order positions=\"1 2 3 4\"/>\n"
               "      <order positions=\"1 2 3 4\"/>\n      <order positions=\"3 4 1 2\"/>\n"
               "      <order positions=\"4 3 2 1\"/>\n    </orders>\n  </combined>\n"),
       6, "not a Latin square"},
      {"no inconsistent setting",
       setText("  <combined>\n    <intent name=\"abrupt\"/>\n  </combined>\n"), 5,
       "needs an <inconsistent> setting"},
      {"unknown utterance in a block",
       setText("  <single-parameter utterances=\"nope\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n  </single-parameter>\n"),
       4, "names the utterance 'nope'"},
      {"no block", setText(""), 2, "neither <single-parameter> nor <combined>"},
      {"unknown model on the set",
       "<stimulus-set name=\"t\"\n    model=\"paper2005 greta\">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       2, "<stimulus-set> model: unknown expressivity model \"greta\""},
      {"model twice",
       "<stimulus-set name=\"t\" model=\"gesturelab gesturelab\">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       1, "model 'gesturelab' is listed twice"},
      {"no model named",
       "<stimulus-set name=\"t\" model=\" \">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       1, "'model' names no model"},
      {"unknown model on a block",
       setText("  <single-parameter model=\"paper\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n  </single-parameter>\n"),
       4, "<single-parameter> model: unknown expressivity model \"paper\""},
      {"unknown model on combined",
       setText("  <combined\n    model=\"GestureLab\">\n"
               "    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "  </combined>\n"),
       5, "<combined> model: unknown expressivity model \"GestureLab\""},
  };
  for (const BadCase& c : cases) {
    try {
      parseStimulusSet(c.text, "bad.xml");
      ADD_FAILURE() << c.name << ": no error";
    } catch (const StimuliError& e) {
      EXPECT_EQ(e.subject(), "bad.xml") << c.name;
      EXPECT_EQ(e.line(), c.line) << c.name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.name << ": " << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("bad.xml:" + std::to_string(c.line) + ": ", 0), 0u)
          << e.what();
    }
  }
}

// An attribute written twice on one element (pugixml keeps both; XML forbids it) is an error
// naming the file, the line of the second one and the attribute, on every element of the format.
TEST(SetFormat, AnAttributeWrittenTwiceIsAnError) {
  const struct {
    std::string text, attribute, element;
    int line;
  } cases[] = {
      {"<stimulus-set name=\"t\"\n              name=\"u\">\n"
       "  <utterance file=\"data:utterances/fig2.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       "name", "stimulus-set", 2},
      {"<stimulus-set name=\"t\">\n  <utterance file=\"data:utterances/fig2.apml\"\n"
       "             file=\"data:utterances/fig3.apml\"/>\n" +
           kSingle + "</stimulus-set>\n",
       "file", "utterance", 3},
      {setText("  <video width=\"320\" width=\"640\"/>\n" + kSingle), "width", "video", 4},
      {setText("  <neutral spc=\"0\" spc=\"0.5\"/>\n" + kSingle), "spc", "neutral", 4},
      {setText("  <single-parameter>\n    <dimension name=\"spc\" increase=\"1\" "
               "increase=\"0.5\"/>\n  </single-parameter>\n"),
       "increase", "dimension", 5},
      {setText("  <single-parameter layout=\"sequential\" layout=\"side-by-side\">\n"
               "    <dimension name=\"spc\" increase=\"1\"/>\n  </single-parameter>\n"),
       "layout", "single-parameter", 4},
      {setText("  <combined>\n    <intent name=\"abrupt\" name=\"vigorous\">"
               "<inconsistent tmp=\"-1\"/></intent>\n  </combined>\n"),
       "name", "intent", 5},
      {setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\" "
               "tmp=\"1\"/></intent>\n  </combined>\n"),
       "tmp", "inconsistent", 5},
      {setText("  <combined>\n    <intent name=\"abrupt\"><inconsistent tmp=\"-1\"/></intent>\n"
               "    <orders>\n      <order positions=\"1 2 3 4\" positions=\"2 1 4 3\"/>\n"
               "      <order positions=\"2 1 4 3\"/>\n      <order positions=\"3 4 1 2\"/>\n"
               "      <order positions=\"4 3 2 1\"/>\n    </orders>\n  </combined>\n"),
       "positions", "order", 7},
  };
  for (const auto& c : cases) {
    try {
      parseStimulusSet(c.text, "bad.xml");
      ADD_FAILURE() << c.attribute << " twice on <" << c.element << ">: no error";
    } catch (const StimuliError& e) {
      EXPECT_EQ(e.subject(), "bad.xml") << c.text;
      EXPECT_EQ(e.line(), c.line) << c.text << e.what();
      EXPECT_NE(
          e.message().find("duplicate attribute '" + c.attribute + "' on <" + c.element + ">"),
          std::string::npos)
          << e.what();
    }
  }
}

// Errors found when the named files are read or the settings resolved: still file:line.
TEST(SetFormat, MissingFilesAndUnknownIntentsNameTheirLine) {
  testing::TempDir dir("gesturelab_stimuli");
  const std::string path = dir.file("s.xml");
  std::ofstream(path) << "<stimulus-set name=\"t\">\n  <utterance file=\"nowhere.apml\"/>\n" +
                             kSingle + "</stimulus-set>\n";
  const StimulusSet set = loadStimulusSet(path);
  try {
    loadInputs(set, dataRoot(), kVersion);
    ADD_FAILURE() << "no error for a missing utterance";
  } catch (const StimuliError& e) {
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.apml"), std::string::npos) << e.what();
  }
  std::ofstream(path) << setText(
      "  <combined>\n    <intent name=\"dreamy\">\n"
      "      <inconsistent tmp=\"1\"/>\n    </intent>\n"
      "  </combined>\n");
  const StimulusSet set2 = loadStimulusSet(path);
  const Inputs in = loadInputs(set2, dataRoot(), kVersion);
  try {
    expandSet(set2, in);
    ADD_FAILURE() << "no error for an unknown intent";
  } catch (const StimuliError& e) {
    EXPECT_EQ(e.line(), 5) << e.what();
    EXPECT_NE(std::string(e.what()).find("dreamy"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gesturelab::stimuli
