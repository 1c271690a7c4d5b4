// Tests for the gesture lexicon (synth/lexicon.h) and the shipped lexicon data
// (synth/data/lexicon/, documented in docs/gesture-language.md).
#include "synth/lexicon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <glm/geometric.hpp>
#include <random>
#include <set>
#include <string>

#include "synth/agent.h"
#include "tests/synth/error_expect.h"
#include "tests/test_data.h"

namespace gesturelab::synth {
namespace {

using synth::testing::expectSynthError;

namespace fs = std::filesystem;

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

ApmlTag tag(const std::string& element, std::map<std::string, std::string> attrs = {}) {
  ApmlTag t;
  t.element = element;
  t.attrs = std::move(attrs);
  return t;
}

std::string matchedName(const Lexicon& lex, const ApmlTag& t) {
  const GesturePrototype* g = lex.match(t);
  return g ? g->name : std::string("<none>");
}

const Lexicon& shipped() {
  static const Lexicon lex = Lexicon::load(test_data::dataDir().lexiconDir());
  return lex;
}

// A scratch lexicon folder, removed at the end of the test.
class ScratchDir {
 public:
  ScratchDir()
      : path_(fs::temp_directory_path() /
              ("gesturelab_lexicon_test_" + std::to_string(std::random_device{}()) + "_" +
               std::to_string(counter_++))) {
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream out(path_ / name, std::ios::binary);
    out << text;
  }
  // Copies a shipped gesture file (a valid prototype) under its own name.
  void copyShipped(const std::string& name) const {
    fs::copy_file(test_data::dataDir().lexiconDir() + "/" + name + ".gesture",
                  path_ / (name + ".gesture"), fs::copy_options::overwrite_existing);
  }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

SynthError loadError(const std::string& dir) {
  return expectSynthError([&] { Lexicon::load(dir); }, dir);
}

TEST(Lexicon, ShippedLexiconLoads) {
  const Lexicon& lex = shipped();
  ASSERT_FALSE(lex.rules().empty());
  for (const LexiconRule& r : lex.rules()) {
    SCOPED_TRACE(r.gesture);
    const GesturePrototype* g = lex.find(r.gesture);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->name, r.gesture);
    EXPECT_GE(g->strokeEnd(), 0);
    EXPECT_LE(g->strokeBegin(), g->strokeEnd());
    EXPECT_EQ(r.loc.file, test_data::dataDir().lexiconDir() + "/functions.xml");
    EXPECT_GT(r.loc.line, 1);
  }
  EXPECT_EQ(lex.rest().name, "rest");
  EXPECT_TRUE(lex.rest().isRest());
  EXPECT_EQ(lex.find("rest"), &lex.rest());
  EXPECT_EQ(lex.find("no_such_gesture"), nullptr);
}

TEST(Lexicon, EveryShippedGestureFileParsesAndIsUsed) {
  const Lexicon& lex = shipped();
  std::set<std::string> referenced;
  for (const LexiconRule& r : lex.rules()) referenced.insert(r.gesture);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(test_data::dataDir().lexiconDir())) {
    if (entry.path().extension() != ".gesture") continue;
    ++files;
    const std::string stem = entry.path().stem().string();
    SCOPED_TRACE(stem);
    GesturePrototype g = loadGesture(entry.path().string());
    EXPECT_EQ(g.name, stem);
    if (stem == "rest") {
      EXPECT_TRUE(g.isRest());
    } else {
      EXPECT_FALSE(g.isRest());
      EXPECT_TRUE(referenced.count(stem)) << stem << " is not named by any rule";
    }
    for (const KeyFrame& f : g.frames) {
      EXPECT_EQ(f.right.has_value(), g.hands != Handedness::Left);
      EXPECT_EQ(f.left.has_value(), g.hands != Handedness::Right);
    }
  }
  EXPECT_GE(files, 9);
}

TEST(Lexicon, RulesMatchTheIntendedTags) {
  const Lexicon& lex = shipped();
  struct Case {
    ApmlTag tag;
    std::string gesture;
  };
  const Case cases[] = {
      {tag("emphasis", {{"deictic", "you"}}), "deictic_you"},
      {tag("emphasis", {{"deictic", "you-fig3"}}), "deictic_you_fig3"},
      {tag("emphasis", {{"deictic", "listener"}}), "point_listener"},
      {tag("emphasis", {{"deictic", "me"}}), "deictic_self"},
      {tag("emphasis", {{"deictic", "self"}}), "deictic_self"},
      {tag("emphasis", {{"deictic", "myself"}}), "deictic_self"},
      {tag("emphasis", {{"metaphor", "reject"}}), "reject"},
      {tag("emphasis", {{"metaphor", "offer"}}), "metaphoric_offer"},
      {tag("emphasis", {{"iconic", "round"}}), "circumscribe"},
      {tag("emphasis", {{"iconic", "object"}}), "circumscribe"},
      {tag("emphasis", {{"iconic", "big"}}), "iconic_big"},
      {tag("emphasis", {{"iconic", "large"}}), "iconic_big"},
      {tag("performative", {{"type", "offer"}}), "metaphoric_offer"},
      {tag("performative", {{"type", "suggest"}}), "metaphoric_offer"},
      // Values no specific rule knows fall through to the catch-all beat.
      {tag("emphasis", {{"deictic", "there"}}), "beat"},
      {tag("emphasis", {{"metaphor", "Reject"}}), "beat"},  // values are case-sensitive
      {tag("emphasis", {{"iconic", "square"}}), "beat"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.gesture);
    EXPECT_EQ(matchedName(lex, c.tag), c.gesture);
  }
}

TEST(Lexicon, PaperUtteranceTagsMatch) {
  // Fig. 2 lines 4 and 7, and the rest of the §5.1 utterance as the built-in APML writes it.
  const Lexicon& lex = shipped();
  EXPECT_EQ(
      matchedName(lex, tag("emphasis",
                           {{"x-pitchaccent", "Hstar"}, {"deictic", "you"}, {"intensity", "0.4"}})),
      "deictic_you");
  EXPECT_EQ(
      matchedName(lex, tag("emphasis", {{"x-pitchaccent", "LplusHstar"}, {"intensity", "0.4"}})),
      "beat");
  EXPECT_EQ(matchedName(lex, tag("emphasis", {{"x-pitchaccent", "Hstar"}, {"deictic", "me"}})),
            "deictic_self");
  EXPECT_EQ(matchedName(lex, tag("emphasis", {{"x-pitchaccent", "Hstar"}, {"metaphor", "reject"}})),
            "reject");
  EXPECT_EQ(matchedName(lex, tag("emphasis", {{"x-pitchaccent", "Hstar"}, {"iconic", "round"}})),
            "circumscribe");
}

TEST(Lexicon, CatchAllMatchesABareEmphasis) {
  const Lexicon& lex = shipped();
  EXPECT_EQ(matchedName(lex, tag("emphasis")), "beat");
  EXPECT_EQ(shipped().rules().back().element, "emphasis");
  EXPECT_TRUE(shipped().rules().back().attr.empty());
  EXPECT_EQ(shipped().rules().back().gesture, "beat");
}

TEST(Lexicon, TagsWithoutARuleGiveNullptr) {
  const Lexicon& lex = shipped();
  EXPECT_EQ(lex.match(tag("rheme")), nullptr);
  EXPECT_EQ(lex.match(tag("theme")), nullptr);
  EXPECT_EQ(lex.match(tag("boundary", {{"type", "LH"}})), nullptr);
  EXPECT_EQ(lex.match(tag("performative", {{"type", "announce"}})), nullptr);  // Fig. 2 line 1
  EXPECT_EQ(lex.match(tag("performative")), nullptr);
  EXPECT_EQ(lex.match(tag("Emphasis")), nullptr);  // element names are case-sensitive
}

TEST(Lexicon, FirstRuleInFileOrderWins) {
  ScratchDir d;
  d.copyShipped("beat");
  d.copyShipped("reject");
  d.copyShipped("rest");
  d.write("functions.xml",
          "<lexicon>\n"
          "  <rule element=\"emphasis\" attr=\"metaphor\" gesture=\"reject\"/>\n"
          "  <rule element=\"emphasis\" attr=\"metaphor\" value=\"beat\" gesture=\"beat\"/>\n"
          "  <rule element=\"emphasis\" gesture=\"beat\"/>\n"
          "</lexicon>\n");
  Lexicon lex = Lexicon::load(d.str());
  ASSERT_EQ(lex.rules().size(), 3u);
  EXPECT_EQ(lex.rules()[1].loc.line, 3);
  EXPECT_EQ(lex.rules()[1].loc.column, 3);
  // attr without value matches any value of the attribute, and comes first.
  EXPECT_EQ(matchedName(lex, tag("emphasis", {{"metaphor", "beat"}})), "reject");
  EXPECT_EQ(matchedName(lex, tag("emphasis", {{"metaphor", ""}})), "reject");
  EXPECT_EQ(matchedName(lex, tag("emphasis", {{"other", "x"}})), "beat");
  EXPECT_EQ(lex.rest().name, "rest");  // rest="rest" is the default
}

TEST(Lexicon, MirroredPrototypesHaveLeftEqualToRight) {
  const Lexicon& lex = shipped();
  int mirrored = 0;
  for (const char* name : {"deictic_self", "circumscribe", "metaphoric_offer", "iconic_big"}) {
    SCOPED_TRACE(name);
    const GesturePrototype* g = lex.find(name);
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->hands, Handedness::Both);
    EXPECT_TRUE(g->mirrored);
    for (const KeyFrame& f : g->frames) {
      ASSERT_TRUE(f.right && f.left);
      EXPECT_EQ(f.left->arm.x, f.right->arm.x);
      EXPECT_EQ(f.left->arm.y, f.right->arm.y);
      EXPECT_EQ(f.left->arm.z, f.right->arm.z);
      EXPECT_EQ(f.left->hand.form, f.right->hand.form);
      EXPECT_EQ(f.left->wrist.finger_base, f.right->wrist.finger_base);
      EXPECT_EQ(f.left->wrist.palm, f.right->wrist.palm);
      EXPECT_EQ(f.left->add_noise, f.right->add_noise);
    }
    ++mirrored;
  }
  EXPECT_EQ(mirrored, 4);
  EXPECT_TRUE(lex.rest().mirrored);
}

// §5.2 "preserve semantic value": the hand shapes that carry a gesture's meaning are :fixed, so
// Power does not close them into fists; the beat's is not (§5.4: abrupt forces a fist for beats).
TEST(Lexicon, MeaningCarryingHandShapesAreFixed) {
  const Lexicon& lex = shipped();
  const struct {
    const char* gesture;
    bool fixed;
  } cases[] = {{"deictic_you", true}, {"point_listener", true},   {"circumscribe", true},
               {"reject", false},     {"metaphoric_offer", true}, {"deictic_self", true},
               {"beat", false},       {"deictic_you_fig3", false}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.gesture);
    const GesturePrototype* g = lex.find(c.gesture);
    ASSERT_NE(g, nullptr);
    for (const KeyFrame& f : g->frames) {
      for (const auto* p : {&f.right, &f.left}) {
        if (*p) {
          EXPECT_EQ((*p)->hand.fixed, c.fixed) << "frame at line " << f.loc.line;
        }
      }
    }
  }
}

TEST(Lexicon, PrototypesHaveThePaperShapes) {
  const Lexicon& lex = shipped();
  {  // deictic_you: an index point at the listener (fingers away, +z) that power cannot close,
     // X fixed on every frame, a post-stroke hold with noise
    const GesturePrototype& g = *lex.find("deictic_you");
    for (const KeyFrame& f : g.frames) {
      EXPECT_TRUE(f.right->arm.x_fixed);
      EXPECT_EQ(f.right->hand.form, HandForm::Index);
      EXPECT_TRUE(f.right->hand.fixed);
      EXPECT_EQ(f.right->wrist.finger_base, Direction::Away);
    }
    EXPECT_EQ(g.frames.back().type, FrameType::PostStrokeHold);
    EXPECT_TRUE(g.frames.back().right->add_noise);
  }
  {  // deictic_you_fig3: Fig. 3 as printed, X fixed on every frame, a post-stroke hold with noise
    const GesturePrototype& g = *lex.find("deictic_you_fig3");
    for (const KeyFrame& f : g.frames) EXPECT_TRUE(f.right->arm.x_fixed);
    EXPECT_EQ(g.frames.back().type, FrameType::PostStrokeHold);
    EXPECT_TRUE(g.frames.back().right->add_noise);
  }
  {  // point_listener: an index point whose shape power cannot close
    const GesturePrototype& g = *lex.find("point_listener");
    const HandPose& p = *g.frames[static_cast<std::size_t>(g.strokeEnd())].right;
    EXPECT_EQ(p.hand.form, HandForm::Index);
    EXPECT_TRUE(p.hand.fixed);
    EXPECT_TRUE(p.arm.x_fixed);
  }
  {  // beat: a downward flick near the centre, hand not fixed
    const GesturePrototype& g = *lex.find("beat");
    EXPECT_EQ(g.hands, Handedness::Right);
    const HandPose& a = *g.frames[static_cast<std::size_t>(g.strokeBegin())].right;
    const HandPose& b = *g.frames[static_cast<std::size_t>(g.strokeEnd())].right;
    EXPECT_EQ(a.arm.y, SectorY::CC);
    EXPECT_EQ(b.arm.y, SectorY::LowerC);
    EXPECT_EQ(b.arm.x, SectorX::C);
    EXPECT_EQ(b.arm.z, SectorZ::Middle);
    for (const KeyFrame& f : g.frames) EXPECT_FALSE(f.right->hand.fixed);
  }
  {  // deictic_self: both hands end near the chest, each on its own side, palms towards the
     // body, fingers up (so that the hands never overlap at the midline)
    const GesturePrototype& g = *lex.find("deictic_self");
    const HandPose& e = *g.frames[static_cast<std::size_t>(g.strokeEnd())].right;
    ASSERT_TRUE(e.arm.position.has_value());
    EXPECT_GT(e.arm.position->x, 0.0);  // towards the hand's own side of the midline
    EXPECT_GT(e.arm.position->z, 0.0);  // in front of the solar plexus
    EXPECT_TRUE(e.arm.z_fixed);
    EXPECT_EQ(e.wrist.finger_base, Direction::Up);
    EXPECT_EQ(e.wrist.palm, Direction::Towards);
  }
  {  // reject: right arm from shoulder level down and out, a curved stroke
    const GesturePrototype& g = *lex.find("reject");
    EXPECT_EQ(g.hands, Handedness::Right);
    int b = g.strokeBegin(), e = g.strokeEnd();
    EXPECT_EQ(g.frames[static_cast<std::size_t>(b)].type, FrameType::StrokeStart);
    EXPECT_GE(e - b, 2);
    for (int i = b + 1; i < e; ++i)
      EXPECT_EQ(g.frames[static_cast<std::size_t>(i)].type, FrameType::Stroke);
    const HandPose& s = *g.frames[static_cast<std::size_t>(b)].right;
    const HandPose& t = *g.frames[static_cast<std::size_t>(e)].right;
    EXPECT_TRUE(s.arm.y == SectorY::UpperC || s.arm.y == SectorY::UpperP);
    EXPECT_EQ(t.arm.y, SectorY::LowerP);
    EXPECT_TRUE(t.arm.x == SectorX::P || t.arm.x == SectorX::EP);
    EXPECT_LT(static_cast<int>(t.arm.x), static_cast<int>(s.arm.x));  // outwards
    EXPECT_TRUE(t.wrist.palm == Direction::Down || t.wrist.palm == Direction::Outwards);
  }
  {  // circumscribe: two-handed, cupped, several stroke keys in front of the torso, within the
     // periphery
    const GesturePrototype& g = *lex.find("circumscribe");
    int strokes = 0;
    for (const KeyFrame& f : g.frames) {
      if (f.type == FrameType::Stroke) ++strokes;
      EXPECT_EQ(f.right->hand.form, HandForm::Cup);
      EXPECT_TRUE(f.right->arm.x == SectorX::P || f.right->arm.x == SectorX::C ||
                  f.right->arm.x == SectorX::CC);
      EXPECT_TRUE(f.right->arm.z == SectorZ::Middle || f.right->arm.z == SectorZ::Far);
    }
    EXPECT_GE(strokes, 2);
  }
  {  // metaphoric_offer: palms up; iconic_big: hands apart at the periphery
    const GesturePrototype& offer = *lex.find("metaphoric_offer");
    EXPECT_EQ(offer.frames[static_cast<std::size_t>(offer.strokeEnd())].right->wrist.palm,
              Direction::Up);
    const GesturePrototype& big = *lex.find("iconic_big");
    EXPECT_EQ(big.frames[static_cast<std::size_t>(big.strokeEnd())].right->arm.x, SectorX::P);
  }
}

TEST(Lexicon, RestPoseHangsByTheThighsWithinReach) {
  const GesturePrototype& rest = shipped().rest();
  ASSERT_EQ(rest.frames.size(), 1u);
  const HandPose& p = *rest.frames[0].right;
  ASSERT_TRUE(p.arm.position.has_value());
  EXPECT_TRUE(p.arm.x_fixed && p.arm.y_fixed && p.arm.z_fixed);
  EXPECT_EQ(p.hand.form, HandForm::Open);
  EXPECT_EQ(p.wrist.finger_base, Direction::Down);
  EXPECT_EQ(p.wrist.palm, Direction::Inwards);
  // The default body: shoulder relative to the solar plexus, dx towards the hand's side.
  const BodyDimensions body;
  const glm::dvec3 shoulder{body.shoulder_half_width,
                            body.shoulder_height - body.solar_plexus_height,
                            -body.solar_plexus_front};
  const double reach = body.upper_arm + body.forearm;
  const double d = glm::length(*p.arm.position - shoulder);
  EXPECT_LT(d, reach);         // reachable
  EXPECT_GT(d, 0.95 * reach);  // the arm hangs almost straight
  EXPECT_LT(body.solar_plexus_height + p.arm.position->y, body.hip_height);  // by the thighs
  EXPECT_GT(p.arm.position->x, body.shoulder_half_width - 0.01);             // beside the body
}

// An attribute written twice on one element (pugixml keeps both; XML forbids it) is an error at
// the second one, naming the file, its line and column, and the attribute.
TEST(Lexicon, AnAttributeWrittenTwiceIsAnError) {
  const struct {
    std::string text, attribute, element;
    int line, column;
  } cases[] = {
      {"<lexicon>\n  <rule element=\"emphasis\" element=\"rheme\" gesture=\"beat\"/>\n</lexicon>\n",
       "element", "rule", 2, 28},
      {"<lexicon>\n  <rule element=\"emphasis\" gesture=\"beat\"\n        gesture=\"wave\"/>\n"
       "</lexicon>\n",
       "gesture", "rule", 3, 9},
      {"<lexicon>\n  <rule element=\"emphasis\" attr=\"x\" value=\"1\" value=\"2\" "
       "gesture=\"beat\"/>\n</lexicon>\n",
       "value", "rule", 2, 47},
      {"<lexicon rest=\"rest\" rest=\"idle\">\n  <rule element=\"emphasis\" gesture=\"beat\"/>\n"
       "</lexicon>\n",
       "rest", "lexicon", 1, 22},
  };
  for (const auto& c : cases) {
    ScratchDir d;
    d.copyShipped("rest");
    d.copyShipped("beat");
    d.write("functions.xml", c.text);
    const SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("functions.xml")) << c.text;
    EXPECT_EQ(e.location().line, c.line) << c.text;
    EXPECT_EQ(e.location().column, c.column) << c.text;
    EXPECT_TRUE(
        contains(e.message(), "duplicate attribute '" + c.attribute + "' on <" + c.element + ">"))
        << e.what();
  }
}

TEST(Lexicon, LoadErrors) {
  {  // missing functions.xml names the path
    ScratchDir d;
    SynthError e = loadError(d.str());
    EXPECT_TRUE(contains(e.what(), d.file("functions.xml"))) << e.what();
  }
  {  // malformed XML: the line and column of pugixml's offset
    ScratchDir d;
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"beat\"/>\n  </rules>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("functions.xml"));
    EXPECT_EQ(e.location().line, 3);
    EXPECT_TRUE(contains(e.what(), "malformed XML")) << e.what();
  }
  {  // unclosed element: reported at the end of the text
    ScratchDir d;
    d.write("functions.xml", "<lexicon>\n<rule element=\"emphasis\" gesture=\"beat\"/>\n");
    SynthError e = loadError(d.str());
    EXPECT_GE(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "malformed XML")) << e.what();
  }
  {  // wrong root element
    ScratchDir d;
    d.write("functions.xml", "<?xml version=\"1.0\"?>\n<rules/>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "(expected <lexicon>)")) << e.what();
  }
  {  // unknown attribute on <lexicon>
    ScratchDir d;
    d.write("functions.xml", "<lexicon idle=\"rest\">\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 1);
    EXPECT_TRUE(contains(e.what(), "unknown attribute 'idle' on <lexicon>")) << e.what();
  }
  {  // unknown attribute on <rule>
    ScratchDir d;
    d.write(
        "functions.xml",
        "<lexicon>\n\n  <rule element=\"emphasis\" gesture=\"beat\" weight=\"2\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 3);
    EXPECT_EQ(e.location().column, 3);
    EXPECT_TRUE(contains(e.what(),
                         "unknown attribute 'weight' on <rule> (expected element, attr, "
                         "value or gesture)"))
        << e.what();
  }
  {  // missing gesture attribute
    ScratchDir d;
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" attr=\"deictic\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "without a gesture attribute")) << e.what();
  }
  {  // missing element attribute
    ScratchDir d;
    d.write("functions.xml", "<lexicon>\n  <rule gesture=\"beat\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "without an element attribute")) << e.what();
  }
  {  // value without attr
    ScratchDir d;
    d.write(
        "functions.xml",
        "<lexicon>\n  <rule element=\"emphasis\" value=\"you\" gesture=\"beat\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "with a value but no attr")) << e.what();
  }
  {  // unknown element
    ScratchDir d;
    d.write("functions.xml",
            "<lexicon>\n  <rul element=\"emphasis\" gesture=\"beat\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "unknown element <rul> in <lexicon> (expected <rule>)"))
        << e.what();
  }
  {  // a gesture name that is not a plain file name
    ScratchDir d;
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"../beat\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "bad gesture name '../beat'")) << e.what();
  }
  {  // a rule naming a gesture without a file: the rule's line and the missing path
    ScratchDir d;
    d.copyShipped("rest");
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"wave\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("functions.xml"));
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), d.file("wave.gesture"))) << e.what();
  }
  {  // missing rest file names the path
    ScratchDir d;
    d.copyShipped("beat");
    d.write(
        "functions.xml",
        "<lexicon rest=\"idle\">\n  <rule element=\"emphasis\" gesture=\"beat\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_TRUE(contains(e.what(), d.file("idle.gesture"))) << e.what();
  }
  {  // a rule naming the rest gesture
    ScratchDir d;
    d.copyShipped("rest");
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"rest\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().line, 2);
    EXPECT_TRUE(contains(e.what(), "names the rest gesture")) << e.what();
  }
  {  // a gesture file whose GESTURE name is not its file name
    ScratchDir d;
    d.copyShipped("rest");
    d.write("wave.gesture",
            "GESTURE beat\nSTARTFRAME\nFRAMETYPE stroke_end\nARM XC YCC ZMiddle\nENDFRAME\n");
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"wave\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("wave.gesture"));
    EXPECT_EQ(e.location().line, 1);
    EXPECT_TRUE(contains(e.what(), "(expected wave, the file's name)")) << e.what();
  }
  {  // a syntax error inside a prototype is reported in that file
    ScratchDir d;
    d.copyShipped("rest");
    d.write("wave.gesture",
            "GESTURE wave\nSTARTFRAME\nFRAMETYPE stroke_end\nARM XC YCC ZMid\nENDFRAME\n");
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"wave\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("wave.gesture"));
    EXPECT_EQ(e.location().line, 4);
    EXPECT_TRUE(contains(e.what(), "unknown Z sector 'ZMid'")) << e.what();
  }
  {  // a rest file with the right name but stroke frames
    ScratchDir d;
    d.copyShipped("beat");
    d.write("idle.gesture",
            "GESTURE idle\nSTARTFRAME\nFRAMETYPE stroke_end\nARM XC YCC ZMiddle\nENDFRAME\n");
    d.write(
        "functions.xml",
        "<lexicon rest=\"idle\">\n  <rule element=\"emphasis\" gesture=\"beat\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("idle.gesture"));
    EXPECT_TRUE(contains(e.what(), "has non-rest frames")) << e.what();
  }
  {  // a rule gesture made only of rest frames
    ScratchDir d;
    d.copyShipped("rest");
    d.write("still.gesture",
            "GESTURE still\nSTARTFRAME\nFRAMETYPE rest\nPOSITION 0.2 -0.33 -0.05\nENDFRAME\n");
    d.write("functions.xml",
            "<lexicon>\n  <rule element=\"emphasis\" gesture=\"still\"/>\n</lexicon>\n");
    SynthError e = loadError(d.str());
    EXPECT_EQ(e.location().file, d.file("still.gesture"));
    EXPECT_TRUE(contains(e.what(), "has only rest frames")) << e.what();
  }
}

}  // namespace
}  // namespace gesturelab::synth
