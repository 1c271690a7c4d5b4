// Tests for the gesture specification language (synth/gesture_lang.h, docs/gesture-language.md).
#include "synth/gesture_lang.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>

#include "tests/synth/error_expect.h"
#include "tests/test_data.h"

namespace gesturelab::synth {
namespace {

using synth::testing::expectSynthError;

// Fig. 3 of the paper with its three frames stacked vertically (the paper prints them side by
// side), preceded by the GESTURE header the language requires. ADDNOISE belongs to the
// post-stroke hold (docs/gesture-language.md, "Fig. 3").
constexpr const char* kFig3 = R"(GESTURE deictic_you
STARTFRAME
FRAMETYPE stroke_start
ARM XC:fixed YUpperC ZMiddle
HAND form_open thumb_default
WRIST FBIInwards PalmTowards
ENDFRAME
STARTFRAME
FRAMETYPE stroke_end
ARM XC:fixed YLowerC ZMiddle
HAND form_open thumb_default
WRIST FBIInwards PalmTowards
ENDFRAME
STARTFRAME
FRAMETYPE post_stroke_hold
ARM XC:fixed YLowerC ZMiddle
HAND form_open thumb_default
WRIST FBIInwards PalmTowards
ADDNOISE
ENDFRAME
)";

// The error parseGesture throws for `text` (as file "test.gesture"); fails the test if none.
SynthError parseError(const std::string& text) {
  return expectSynthError([&] { parseGesture(text, "test.gesture"); }, text);
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// Checks file, line and a key phrase of the error for `text`.
#define EXPECT_GESTURE_ERROR(text, line_no, phrase)                       \
  do {                                                                    \
    SynthError e_ = parseError(text);                                     \
    EXPECT_EQ(e_.location().file, "test.gesture") << e_.what();           \
    EXPECT_EQ(e_.location().line, (line_no)) << e_.what();                \
    EXPECT_TRUE(contains(e_.what(), (phrase)))                            \
        << "message: " << e_.what() << "\nexpected phrase: " << (phrase); \
  } while (0)

// A minimal valid one-handed frame body.
const std::string kPose = "ARM XC YCC ZMiddle\n";

std::string frame(const std::string& type, const std::string& body = kPose) {
  return "STARTFRAME\nFRAMETYPE " + type + "\n" + body + "ENDFRAME\n";
}

double meanCurl(const FingerCurl& c) { return std::accumulate(c.begin(), c.end(), 0.0) / 5.0; }

TEST(GestureLang, Fig3ParsesAsWritten) {
  GesturePrototype g = parseGesture(kFig3, "fig3.gesture");
  EXPECT_EQ(g.name, "deictic_you");
  EXPECT_EQ(g.hands, Handedness::Right);
  EXPECT_FALSE(g.mirrored);
  ASSERT_EQ(g.frames.size(), 3u);
  EXPECT_EQ(g.frames[0].type, FrameType::StrokeStart);
  EXPECT_EQ(g.frames[1].type, FrameType::StrokeEnd);
  EXPECT_EQ(g.frames[2].type, FrameType::PostStrokeHold);
  const SectorY ys[3] = {SectorY::UpperC, SectorY::LowerC, SectorY::LowerC};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE(i);
    const KeyFrame& f = g.frames[i];
    ASSERT_TRUE(f.right.has_value());
    EXPECT_FALSE(f.left.has_value());
    const HandPose& p = *f.right;
    EXPECT_EQ(p.arm.x, SectorX::C);
    EXPECT_TRUE(p.arm.x_fixed);
    EXPECT_FALSE(p.arm.y_fixed);
    EXPECT_FALSE(p.arm.z_fixed);
    EXPECT_EQ(p.arm.y, ys[i]);
    EXPECT_EQ(p.arm.z, SectorZ::Middle);
    EXPECT_FALSE(p.arm.position.has_value());
    EXPECT_EQ(p.hand.form, HandForm::Open);
    EXPECT_EQ(p.hand.thumb, ThumbForm::Default);
    EXPECT_FALSE(p.hand.fixed);
    EXPECT_EQ(p.wrist.finger_base, Direction::Inwards);  // FBIInwards accepted
    EXPECT_EQ(p.wrist.palm, Direction::Towards);
    EXPECT_FALSE(p.wrist.fixed);
    EXPECT_FALSE(p.swivel.has_value());
    EXPECT_EQ(p.add_noise, i == 2);
  }
  EXPECT_EQ(g.frames[0].loc.line, 2);
  EXPECT_EQ(g.frames[1].loc.line, 8);
  EXPECT_EQ(g.frames[2].loc.line, 14);
  EXPECT_EQ(g.frames[0].loc.file, "fig3.gesture");
  EXPECT_EQ(g.strokeBegin(), 0);
  EXPECT_EQ(g.strokeEnd(), 1);
  EXPECT_FALSE(g.isRest());
}

// The shipped deictic_you points with the index finger; Fig. 3 as printed is the variant file
// deictic_you_fig3.gesture, which differs from the figure only in its GESTURE name.
TEST(GestureLang, ShippedFig3VariantIsFig3) {
  GesturePrototype fig = parseGesture(kFig3);
  const std::string path = test_data::dataDir().lexiconDir() + "/deictic_you_fig3.gesture";
  GesturePrototype file = loadGesture(path);
  ASSERT_EQ(file.frames.size(), fig.frames.size());
  EXPECT_EQ(file.name, "deictic_you_fig3");
  EXPECT_EQ(file.hands, fig.hands);
  for (std::size_t i = 0; i < fig.frames.size(); ++i) {
    SCOPED_TRACE(i);
    const HandPose& a = *fig.frames[i].right;
    const HandPose& b = *file.frames[i].right;
    EXPECT_EQ(fig.frames[i].type, file.frames[i].type);
    EXPECT_EQ(a.arm.x, b.arm.x);
    EXPECT_EQ(a.arm.y, b.arm.y);
    EXPECT_EQ(a.arm.z, b.arm.z);
    EXPECT_EQ(a.arm.x_fixed, b.arm.x_fixed);
    EXPECT_EQ(a.hand.form, b.hand.form);
    EXPECT_EQ(a.wrist.finger_base, b.wrist.finger_base);
    EXPECT_EQ(a.wrist.palm, b.wrist.palm);
    EXPECT_EQ(a.add_noise, b.add_noise);
    EXPECT_EQ(a.hand.fixed, b.hand.fixed);
    EXPECT_FALSE(file.frames[i].left.has_value());
  }
  EXPECT_EQ(file.frames[0].loc.file, path);
}

TEST(GestureLang, CommentsBlankLinesIndentationAndCrLf) {
  GesturePrototype g = parseGesture(
      "# a comment line\r\n"
      "\r\n"
      "   GESTURE   tidy   # trailing comment\r\n"
      "\tHANDS right\r\n"
      "STARTFRAME\r\n"
      "  FRAMETYPE stroke_end # the one frame\r\n"
      "  ARM XP YUpperP ZFar\r\n"
      "ENDFRAME\r\n");
  EXPECT_EQ(g.name, "tidy");
  ASSERT_EQ(g.frames.size(), 1u);
  EXPECT_EQ(g.frames[0].right->arm.x, SectorX::P);
  EXPECT_EQ(g.frames[0].right->arm.y, SectorY::UpperP);
  EXPECT_EQ(g.frames[0].right->arm.z, SectorZ::Far);
  EXPECT_EQ(g.frames[0].loc.line, 5);
  EXPECT_EQ(g.loc.line, 3);
}

TEST(GestureLang, EveryTokenOfEverySlot) {
  const char* xs[] = {"XEP", "XP", "XC", "XCC", "XOppC"};
  const char* ys[] = {"YUpperEP", "YUpperP", "YUpperC", "YCC", "YLowerC", "YLowerP", "YLowerEP"};
  const char* zs[] = {"ZNear", "ZMiddle", "ZFar"};
  for (int i = 0; i < 5; ++i) {
    GesturePrototype g = parseGesture(
        std::string("GESTURE g\n") +
        frame("stroke_end", std::string("ARM ") + xs[i] + " " + ys[i] + " " + zs[i % 3] + "\n"));
    EXPECT_EQ(static_cast<int>(g.frames[0].right->arm.x), i);
    EXPECT_EQ(static_cast<int>(g.frames[0].right->arm.y), i);
    EXPECT_EQ(static_cast<int>(g.frames[0].right->arm.z), i % 3);
    EXPECT_EQ(tokenName(g.frames[0].right->arm.x), xs[i]);
    EXPECT_EQ(tokenName(g.frames[0].right->arm.y), ys[i]);
  }
  EXPECT_EQ(tokenName(SectorY::LowerEP), "YLowerEP");
  EXPECT_EQ(tokenName(SectorZ::Far), "ZFar");
  const char* forms[] = {"form_open", "form_flat",  "form_fist", "form_index",
                         "form_cup",  "form_pinch", "form_thumb"};
  for (int i = 0; i < 7; ++i) {
    GesturePrototype g = parseGesture(std::string("GESTURE g\n") +
                                      frame("stroke_end", kPose + "HAND " + forms[i] + "\n"));
    EXPECT_EQ(static_cast<int>(g.frames[0].right->hand.form), i);
    EXPECT_EQ(tokenName(g.frames[0].right->hand.form), forms[i]);
  }
  const char* thumbs[] = {"thumb_default", "thumb_away", "thumb_over"};
  for (int i = 0; i < 3; ++i) {
    GesturePrototype g =
        parseGesture(std::string("GESTURE g\n") +
                     frame("stroke_end", kPose + "HAND form_fist " + thumbs[i] + "\n"));
    EXPECT_EQ(static_cast<int>(g.frames[0].right->hand.thumb), i);
    EXPECT_EQ(tokenName(g.frames[0].right->hand.thumb), thumbs[i]);
  }
  // Every perpendicular finger-base / palm pair.
  const char* dirs[] = {"Up", "Down", "Inwards", "Outwards", "Away", "Towards"};
  int pairs = 0;
  for (int fb = 0; fb < 6; ++fb) {
    for (int palm = 0; palm < 6; ++palm) {
      if (fb / 2 == palm / 2) continue;  // same axis: rejected (see the error test)
      GesturePrototype g = parseGesture(
          std::string("GESTURE g\n") +
          frame("stroke_end", kPose + "WRIST FB" + dirs[fb] + " Palm" + dirs[palm] + "\n"));
      EXPECT_EQ(static_cast<int>(g.frames[0].right->wrist.finger_base), fb);
      EXPECT_EQ(static_cast<int>(g.frames[0].right->wrist.palm), palm);
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, 24);
  EXPECT_EQ(tokenName(Direction::Towards), "Towards");
  EXPECT_EQ(tokenName(Handedness::Both), "both");
}

TEST(GestureLang, FrameTypeNamesRoundTrip) {
  const FrameType all[] = {
      FrameType::Preparation, FrameType::PreStrokeHold,  FrameType::StrokeStart, FrameType::Stroke,
      FrameType::StrokeEnd,   FrameType::PostStrokeHold, FrameType::Retraction,  FrameType::Rest};
  const char* names[] = {"preparation", "pre_stroke_hold",  "stroke_start", "stroke",
                         "stroke_end",  "post_stroke_hold", "retraction",   "rest"};
  for (int i = 0; i < 8; ++i) {
    EXPECT_EQ(toString(all[i]), names[i]);
    EXPECT_EQ(parseFrameType(names[i]), all[i]);
  }
  EXPECT_FALSE(parseFrameType("Stroke").has_value());  // case-sensitive
  EXPECT_FALSE(parseFrameType("").has_value());
}

TEST(GestureLang, AllPhasesInOrderAndRepeatedPathKeys) {
  GesturePrototype g = parseGesture(
      "GESTURE full\n" + frame("preparation") + frame("preparation") + frame("pre_stroke_hold") +
      frame("stroke_start") + frame("stroke") + frame("stroke") + frame("stroke_end") +
      frame("post_stroke_hold") + frame("retraction") + frame("retraction"));
  ASSERT_EQ(g.frames.size(), 10u);
  EXPECT_EQ(g.strokeBegin(), 3);
  EXPECT_EQ(g.strokeEnd(), 6);
}

TEST(GestureLang, StrokeBeginWithoutStrokeStart) {
  // Decision (docs): without stroke_start the first `stroke` key is the stroke start.
  GesturePrototype curved =
      parseGesture("GESTURE g\n" + frame("preparation") + frame("stroke") + frame("stroke") +
                   frame("stroke_end") + frame("retraction"));
  EXPECT_EQ(curved.strokeBegin(), 1);
  EXPECT_EQ(curved.strokeEnd(), 3);
  // Neither: the stroke moves from the frame before the stroke_end.
  GesturePrototype plain = parseGesture("GESTURE g\n" + frame("preparation") + frame("stroke_end"));
  EXPECT_EQ(plain.strokeBegin(), 0);
  EXPECT_EQ(plain.strokeEnd(), 1);
  // The stroke_end alone: begin == end.
  GesturePrototype single = parseGesture("GESTURE g\n" + frame("stroke_end") + frame("retraction"));
  EXPECT_EQ(single.strokeBegin(), 0);
  EXPECT_EQ(single.strokeEnd(), 0);
}

TEST(GestureLang, OmittedLinesInheritFromThePreviousFrame) {
  GesturePrototype g = parseGesture(
      "GESTURE g\n"
      "STARTFRAME\nFRAMETYPE stroke_start\nARM XP:fixed YUpperC ZFar\n"
      "HAND form_pinch:fixed thumb_over\nWRIST FBUp PalmAway:fixed\nSWIVEL 0.8\nADDNOISE\n"
      "ENDFRAME\n"
      "STARTFRAME\nFRAMETYPE stroke_end\nENDFRAME\n"
      "STARTFRAME\nFRAMETYPE post_stroke_hold\nARM XC YCC ZNear\nHAND form_flat\nENDFRAME\n");
  ASSERT_EQ(g.frames.size(), 3u);
  const HandPose& a = *g.frames[0].right;
  const HandPose& b = *g.frames[1].right;
  const HandPose& c = *g.frames[2].right;
  EXPECT_EQ(b.arm.x, SectorX::P);
  EXPECT_TRUE(b.arm.x_fixed);
  EXPECT_EQ(b.arm.y, SectorY::UpperC);
  EXPECT_EQ(b.arm.z, SectorZ::Far);
  EXPECT_EQ(b.hand.form, HandForm::Pinch);
  EXPECT_TRUE(b.hand.fixed);
  EXPECT_EQ(b.hand.thumb, ThumbForm::Over);
  EXPECT_EQ(b.wrist.finger_base, Direction::Up);
  EXPECT_EQ(b.wrist.palm, Direction::Away);
  EXPECT_TRUE(b.wrist.fixed);
  ASSERT_TRUE(b.swivel.has_value());
  EXPECT_DOUBLE_EQ(*b.swivel, 0.8);
  EXPECT_TRUE(a.add_noise);
  EXPECT_FALSE(b.add_noise);  // ADDNOISE is per frame, not inherited
  EXPECT_EQ(c.arm.x, SectorX::C);
  EXPECT_FALSE(c.arm.x_fixed);
  EXPECT_EQ(c.hand.form, HandForm::Flat);
  EXPECT_EQ(c.hand.thumb, ThumbForm::Default);  // a new HAND line resets the thumb
  EXPECT_FALSE(c.hand.fixed);
  EXPECT_EQ(c.wrist.finger_base, Direction::Up);  // still inherited
}

TEST(GestureLang, FirstFrameDefaults) {
  GesturePrototype g = parseGesture("GESTURE g\n" + frame("stroke_end"));
  const HandPose& p = *g.frames[0].right;
  EXPECT_EQ(p.hand.form, HandForm::Open);
  EXPECT_EQ(p.hand.thumb, ThumbForm::Default);
  EXPECT_FALSE(p.hand.fixed);
  EXPECT_EQ(p.wrist.finger_base, Direction::Away);
  EXPECT_EQ(p.wrist.palm, Direction::Inwards);
  EXPECT_FALSE(p.swivel.has_value());
  EXPECT_FALSE(p.add_noise);
}

TEST(GestureLang, FixedHandKeepsFixed) {
  GesturePrototype g =
      parseGesture("GESTURE g\n" + frame("stroke_start", kPose + "HAND form_index:fixed\n") +
                   frame("stroke_end", kPose + "HAND form_index thumb_away\n"));
  EXPECT_TRUE(g.frames[0].right->hand.fixed);
  EXPECT_EQ(g.frames[0].right->hand.form, HandForm::Index);
  EXPECT_FALSE(g.frames[1].right->hand.fixed);
  EXPECT_EQ(g.frames[1].right->hand.thumb, ThumbForm::Away);
}

TEST(GestureLang, PositionWithFixedAxes) {
  GesturePrototype g =
      parseGesture("GESTURE g\n" + frame("stroke_end", "POSITION 0.2:fixed -0.33 +5e-2:fixed\n"));
  const ArmSpec& arm = g.frames[0].right->arm;
  ASSERT_TRUE(arm.position.has_value());
  EXPECT_DOUBLE_EQ(arm.position->x, 0.2);
  EXPECT_DOUBLE_EQ(arm.position->y, -0.33);
  EXPECT_DOUBLE_EQ(arm.position->z, 0.05);
  EXPECT_TRUE(arm.x_fixed);
  EXPECT_FALSE(arm.y_fixed);
  EXPECT_TRUE(arm.z_fixed);
}

TEST(GestureLang, TwoHandedBlocks) {
  GesturePrototype g = parseGesture(
      "GESTURE two\nHANDS both\n"
      "STARTFRAME\nFRAMETYPE stroke_start\n"
      "RIGHT\nARM XP YCC ZMiddle\nHAND form_fist\n"
      "LEFT\nARM XC YUpperC ZFar\nWRIST FBUp PalmInwards\nSWIVEL 0.3\n"
      "ENDFRAME\n"
      "STARTFRAME\nLEFT\nARM XEP YLowerEP ZNear\nRIGHT\nFRAMETYPE stroke_end\nENDFRAME\n");
  EXPECT_EQ(g.hands, Handedness::Both);
  ASSERT_EQ(g.frames.size(), 2u);
  for (const KeyFrame& f : g.frames) {
    ASSERT_TRUE(f.right.has_value());
    ASSERT_TRUE(f.left.has_value());
  }
  EXPECT_EQ(g.frames[0].right->arm.x, SectorX::P);
  EXPECT_EQ(g.frames[0].right->hand.form, HandForm::Fist);
  EXPECT_EQ(g.frames[0].left->arm.x, SectorX::C);
  EXPECT_EQ(g.frames[0].left->hand.form, HandForm::Open);
  EXPECT_EQ(g.frames[0].left->wrist.finger_base, Direction::Up);
  EXPECT_FALSE(g.frames[0].right->swivel.has_value());
  EXPECT_DOUBLE_EQ(*g.frames[0].left->swivel, 0.3);
  // Each hand inherits from its own previous frame.
  EXPECT_EQ(g.frames[1].right->arm.x, SectorX::P);
  EXPECT_EQ(g.frames[1].right->hand.form, HandForm::Fist);
  EXPECT_EQ(g.frames[1].left->arm.x, SectorX::EP);
  EXPECT_EQ(g.frames[1].left->arm.y, SectorY::LowerEP);
  EXPECT_EQ(g.frames[1].left->wrist.finger_base, Direction::Up);
}

TEST(GestureLang, LeftHandedGesture) {
  GesturePrototype g = parseGesture("GESTURE l\nHANDS left\n" + frame("stroke_end"));
  EXPECT_EQ(g.hands, Handedness::Left);
  EXPECT_FALSE(g.frames[0].right.has_value());
  ASSERT_TRUE(g.frames[0].left.has_value());
  EXPECT_EQ(g.frames[0].left->arm.y, SectorY::CC);
}

void expectSamePose(const HandPose& a, const HandPose& b) {
  EXPECT_EQ(a.arm.x, b.arm.x);
  EXPECT_EQ(a.arm.y, b.arm.y);
  EXPECT_EQ(a.arm.z, b.arm.z);
  EXPECT_EQ(a.arm.x_fixed, b.arm.x_fixed);
  EXPECT_EQ(a.arm.y_fixed, b.arm.y_fixed);
  EXPECT_EQ(a.arm.z_fixed, b.arm.z_fixed);
  EXPECT_EQ(a.arm.position.has_value(), b.arm.position.has_value());
  if (a.arm.position && b.arm.position) {
    EXPECT_EQ(*a.arm.position, *b.arm.position);
  }
  EXPECT_EQ(a.hand.form, b.hand.form);
  EXPECT_EQ(a.hand.thumb, b.hand.thumb);
  EXPECT_EQ(a.hand.fixed, b.hand.fixed);
  EXPECT_EQ(a.wrist.finger_base, b.wrist.finger_base);
  EXPECT_EQ(a.wrist.palm, b.wrist.palm);
  EXPECT_EQ(a.wrist.fixed, b.wrist.fixed);
  EXPECT_EQ(a.swivel, b.swivel);
  EXPECT_EQ(a.add_noise, b.add_noise);
}

TEST(GestureLang, MirrorGivesLeftEqualToRight) {
  GesturePrototype g =
      parseGesture("GESTURE m\nHANDS both\nSYMMETRY mirror\n" +
                   frame("stroke_start",
                         "ARM XP:fixed YUpperC ZFar\nHAND form_cup:fixed\nWRIST FBUp PalmInwards\n"
                         "SWIVEL 0.4\nADDNOISE\n") +
                   frame("stroke", "POSITION 0.1 0.0 0.3\n") + frame("stroke_end", ""));
  EXPECT_TRUE(g.mirrored);
  ASSERT_EQ(g.frames.size(), 3u);
  for (std::size_t i = 0; i < g.frames.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(g.frames[i].right.has_value());
    ASSERT_TRUE(g.frames[i].left.has_value());
    expectSamePose(*g.frames[i].right, *g.frames[i].left);
  }
  EXPECT_EQ(g.frames[0].left->arm.x, SectorX::P);
  EXPECT_TRUE(g.frames[0].left->add_noise);
  EXPECT_TRUE(g.frames[2].left->arm.position.has_value());  // inherited, then mirrored
}

TEST(GestureLang, RestGestureNeedsNoStroke) {
  GesturePrototype g =
      parseGesture("GESTURE rest\nHANDS both\nSYMMETRY mirror\n" +
                   frame("rest", "POSITION 0.2 -0.33 -0.05\nWRIST FBDown PalmInwards\n"));
  EXPECT_TRUE(g.isRest());
  EXPECT_EQ(g.strokeBegin(), -1);
  EXPECT_EQ(g.strokeEnd(), -1);
  EXPECT_EQ(g.frames[0].left->wrist.finger_base, Direction::Down);
}

TEST(GestureLang, FingerCurlTable) {
  auto curl = [](HandForm f, ThumbForm t = ThumbForm::Default) {
    return fingerCurl(HandSpec{f, t, false});
  };
  const HandForm all[] = {HandForm::Open, HandForm::Flat,  HandForm::Fist, HandForm::Index,
                          HandForm::Cup,  HandForm::Pinch, HandForm::Thumb};
  for (HandForm f : all)
    for (ThumbForm t : {ThumbForm::Default, ThumbForm::Away, ThumbForm::Over})
      for (double v : curl(f, t)) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0);
      }
  EXPECT_GT(meanCurl(curl(HandForm::Fist)), meanCurl(curl(HandForm::Index)));
  EXPECT_GT(meanCurl(curl(HandForm::Index)), meanCurl(curl(HandForm::Open)));
  EXPECT_GT(meanCurl(curl(HandForm::Open)), meanCurl(curl(HandForm::Flat)));
  EXPECT_EQ(meanCurl(curl(HandForm::Flat)), 0.0);
  FingerCurl index = curl(HandForm::Index);
  EXPECT_LT(index[1], index[2]);  // the pointing finger is the straight one
  FingerCurl thumb = curl(HandForm::Thumb);
  EXPECT_LT(thumb[0], thumb[1]);
  FingerCurl pinch = curl(HandForm::Pinch);
  EXPECT_GT(pinch[1], pinch[2]);
  EXPECT_DOUBLE_EQ(curl(HandForm::Fist)[0], 0.8);
  EXPECT_DOUBLE_EQ(curl(HandForm::Fist, ThumbForm::Away)[0], 0.0);
  EXPECT_DOUBLE_EQ(curl(HandForm::Open, ThumbForm::Over)[0], 0.9);
  // The thumb form changes the thumb only.
  for (std::size_t i = 1; i < 5; ++i)
    EXPECT_EQ(curl(HandForm::Cup, ThumbForm::Over)[i], curl(HandForm::Cup)[i]);
  // `fixed` does not change the shape.
  EXPECT_EQ(fingerCurl(HandSpec{HandForm::Index, ThumbForm::Default, true}), index);
}

TEST(GestureLang, ExactErrorMessage) {
  SynthError e =
      parseError("GESTURE g\nSTARTFRAME\nFRAMETYPE stroke_end\nARM XQ YCC ZMiddle\nENDFRAME\n");
  EXPECT_STREQ(e.what(),
               "test.gesture:4:5: unknown X sector 'XQ' (expected XEP, XP, XC, XCC or XOppC)");
  EXPECT_EQ(e.location().column, 5);
  EXPECT_EQ(e.message(), "unknown X sector 'XQ' (expected XEP, XP, XC, XCC or XOppC)");
}

TEST(GestureLang, HeaderErrors) {
  {  // missing GESTURE before the first frame
    EXPECT_GESTURE_ERROR("HANDS right\n" + frame("stroke_end"), 2, "missing GESTURE");
  }
  {  // missing GESTURE in a file with no frames at all
    EXPECT_GESTURE_ERROR("# nothing\nHANDS right\n", 2, "missing GESTURE");
  }
  {  // empty text
    EXPECT_GESTURE_ERROR("", 1, "missing GESTURE");
  }
  {  // GESTURE without a name / with two
    EXPECT_GESTURE_ERROR("GESTURE\n" + frame("stroke_end"), 1, "GESTURE expects one name");
    EXPECT_GESTURE_ERROR("GESTURE a b\n" + frame("stroke_end"), 1, "GESTURE expects one name");
  }
  {  // bad name characters
    EXPECT_GESTURE_ERROR("GESTURE a/b\n" + frame("stroke_end"), 1, "bad gesture name 'a/b'");
  }
  {  // duplicate GESTURE
    EXPECT_GESTURE_ERROR("GESTURE a\nGESTURE b\n" + frame("stroke_end"), 2, "duplicate GESTURE");
  }
  {  // duplicate HANDS
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS right\nHANDS left\n" + frame("stroke_end"), 3,
                         "duplicate HANDS (first given at line 2)");
  }
  {  // unknown HANDS value
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS Right\n" + frame("stroke_end"), 2,
                         "unknown HANDS value 'Right' (expected right, left or both)");
  }
  {  // unknown SYMMETRY value
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS both\nSYMMETRY mirrored\n" + frame("stroke_end"), 3,
                         "unknown SYMMETRY value 'mirrored' (expected mirror)");
  }
  {  // duplicate SYMMETRY
    EXPECT_GESTURE_ERROR(
        "GESTURE a\nHANDS both\nSYMMETRY mirror\nSYMMETRY mirror\n" + frame("stroke_end"), 4,
        "duplicate SYMMETRY");
  }
  {  // SYMMETRY mirror in a one-handed gesture
    EXPECT_GESTURE_ERROR("GESTURE a\nSYMMETRY mirror\nHANDS right\n" + frame("stroke_end"), 2,
                         "expected HANDS both");
  }
  {  // header line after the first frame
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end") + "HANDS both\n", 6,
                         "before the first STARTFRAME");
  }
  {  // header line inside a frame
    EXPECT_GESTURE_ERROR("GESTURE a\nSTARTFRAME\nHANDS both\n", 3, "HANDS inside a frame");
  }
  {  // unknown keyword before the frames
    EXPECT_GESTURE_ERROR(
        "GESTURE a\nHAND_S right\n" + frame("stroke_end"), 2,
        "unknown keyword 'HAND_S' (expected GESTURE, HANDS, SYMMETRY or STARTFRAME)");
  }
  {  // unknown keyword between frames
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end") + "gesture b\n", 6,
                         "unknown keyword 'gesture' (expected STARTFRAME)");
  }
}

TEST(GestureLang, FrameStructureErrors) {
  {  // missing ENDFRAME at the end of the file: reported at the unclosed STARTFRAME
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_start") + "STARTFRAME\nFRAMETYPE stroke_end\n" + kPose, 6,
        "expected ENDFRAME before the end of the file");
  }
  {  // missing ENDFRAME before the next STARTFRAME
    EXPECT_GESTURE_ERROR(
        "GESTURE a\nSTARTFRAME\nFRAMETYPE stroke_start\n" + kPose + frame("stroke_end"), 5,
        "STARTFRAME inside the frame started at line 2 (expected ENDFRAME");
  }
  {  // ENDFRAME without STARTFRAME
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end") + "ENDFRAME\n", 6,
                         "ENDFRAME without a frame");
  }
  {  // frame line outside a frame
    EXPECT_GESTURE_ERROR("GESTURE a\nARM XC YCC ZMiddle\n" + frame("stroke_end"), 2,
                         "ARM outside a frame (expected STARTFRAME");
  }
  {  // STARTFRAME / ENDFRAME / ADDNOISE / RIGHT take no arguments
    EXPECT_GESTURE_ERROR("GESTURE a\nSTARTFRAME 1\nFRAMETYPE stroke_end\n" + kPose + "ENDFRAME\n",
                         2, "STARTFRAME expects no arguments");
    EXPECT_GESTURE_ERROR("GESTURE a\nSTARTFRAME\nFRAMETYPE stroke_end\n" + kPose + "ENDFRAME x\n",
                         5, "ENDFRAME expects no arguments");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "ADDNOISE 0.1\n"), 5,
                         "ADDNOISE expects no arguments");
  }
  {  // unknown keyword inside a frame
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "PALM up\n"), 5,
                         "unknown keyword 'PALM' in a frame (expected FRAMETYPE, ARM, POSITION");
  }
  {  // missing FRAMETYPE
    EXPECT_GESTURE_ERROR("GESTURE a\nSTARTFRAME\n" + kPose + "ENDFRAME\n", 2,
                         "frame has no FRAMETYPE");
  }
  {  // duplicate FRAMETYPE
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "FRAMETYPE stroke\n" + kPose), 4,
                         "duplicate FRAMETYPE in this frame (first at line 3)");
  }
  {  // duplicate ARM, ARM + POSITION, HAND, WRIST, SWIVEL, ADDNOISE in one hand's block
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + kPose), 5,
                         "duplicate ARM/POSITION");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "POSITION 0 0 0.3\n"), 5,
                         "duplicate ARM/POSITION");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end", kPose + "HAND form_open\nHAND form_fist\n"), 6,
        "duplicate HAND");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end", kPose + "WRIST FBUp PalmAway\nWRIST FBUp PalmAway\n"),
        6, "duplicate WRIST");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "SWIVEL 0.1\nSWIVEL 0.2\n"), 6,
                         "duplicate SWIVEL");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "ADDNOISE\nADDNOISE\n"), 6,
                         "duplicate ADDNOISE");
  }
  {  // the first frame must place the arm
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "HAND form_fist\n"), 2,
                         "first frame of the right hand has no ARM (expected ARM");
  }
  {  // a gesture without frames
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS right\n", 1, "has no frames");
  }
}

TEST(GestureLang, TokenErrors) {
  {  // unknown frame type
    EXPECT_GESTURE_ERROR("GESTURE a\nSTARTFRAME\nFRAMETYPE Stroke_End\n" + kPose + "ENDFRAME\n", 3,
                         "unknown frame type 'Stroke_End' (expected preparation, pre_stroke_hold");
  }
  {  // unknown X / Y / Z sector, each at its column
    SynthError x = parseError("GESTURE a\n" + frame("stroke_end", "ARM XF YCC ZMiddle\n"));
    EXPECT_EQ(x.location().line, 4);
    EXPECT_EQ(x.location().column, 5);
    EXPECT_TRUE(contains(x.what(), "unknown X sector 'XF'")) << x.what();
    SynthError y = parseError("GESTURE a\n" + frame("stroke_end", "ARM XC YUpper ZMiddle\n"));
    EXPECT_EQ(y.location().line, 4);
    EXPECT_EQ(y.location().column, 8);
    EXPECT_TRUE(contains(y.what(),
                         "unknown Y sector 'YUpper' (expected YUpperEP, YUpperP, YUpperC, "
                         "YCC, YLowerC, YLowerP or YLowerEP)"))
        << y.what();
    SynthError z = parseError("GESTURE a\n" + frame("stroke_end", "ARM XC YCC Zmiddle\n"));
    EXPECT_EQ(z.location().column, 12);
    EXPECT_TRUE(contains(z.what(), "unknown Z sector 'Zmiddle' (expected ZNear, ZMiddle or ZFar)"))
        << z.what();
  }
  {  // sector tokens in the wrong slot
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "ARM YCC XC ZMiddle\n"), 4,
                         "unknown X sector 'YCC'");
  }
  {  // ARM with the wrong number of tokens
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "ARM XC YCC\n"), 4,
                         "ARM expects 3 sector tokens (ARM <X> <Y> <Z>), got 2 tokens");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "ARM XC YCC ZMiddle ZFar\n"), 4,
                         "ARM expects 3 sector tokens (ARM <X> <Y> <Z>), got 4 tokens");
  }
  {  // POSITION with the wrong number of tokens / a bad number
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "POSITION 0.1 0.2\n"), 4,
                         "POSITION expects 3 numbers");
    SynthError e = parseError("GESTURE a\n" + frame("stroke_end", "POSITION 0.1 0,2 0.3\n"));
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().column, 14);
    EXPECT_TRUE(contains(e.what(), "bad number '0,2' in POSITION")) << e.what();
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "POSITION 0.1 nan 0.3\n"), 4,
                         "bad number 'nan' in POSITION");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "POSITION 0.1 0.2 0.3m\n"), 4,
                         "bad number '0.3m' in POSITION");
  }
  {  // SWIVEL: bad number, out of range, token count
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "SWIVEL half\n"), 5,
                         "bad number 'half' in SWIVEL");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "SWIVEL -0.1\n"), 5,
                         "SWIVEL -0.1 out of range");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "SWIVEL 2\n"), 5,
                         "SWIVEL 2 out of range");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "SWIVEL\n"), 5,
                         "SWIVEL expects one angle");
  }
  {  // HAND: unknown form, unknown thumb, token count
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "HAND form_claw\n"), 5,
                         "unknown hand form 'form_claw' (expected form_open, form_flat, form_fist, "
                         "form_index, form_cup, form_pinch or form_thumb)");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "HAND form_open thumb_up\n"),
                         5,
                         "unknown thumb form 'thumb_up' (expected thumb_default, thumb_away or "
                         "thumb_over)");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "HAND\n"), 5,
                         "HAND expects a hand form");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end", kPose + "HAND form_open thumb_away thumb_over\n"), 5,
        "HAND expects a hand form");
  }
  {  // WRIST: unknown finger-base / palm direction, token count, parallel directions
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "WRIST FBForward PalmDown\n"),
                         5,
                         "unknown finger-base direction 'FBForward' (expected FBUp, FBDown, "
                         "FBInwards, FBOutwards, FBAway or FBTowards)");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "WRIST PalmDown FBAway\n"), 5,
                         "unknown finger-base direction 'PalmDown'");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end", kPose + "WRIST FBAway Palmdown\n"), 5,
        "unknown palm direction 'Palmdown' (expected PalmUp, PalmDown, PalmInwards, "
        "PalmOutwards, PalmAway or PalmTowards)");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "WRIST FBAway\n"), 5,
                         "WRIST expects 2 tokens");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "WRIST FBUp PalmDown\n"), 5,
                         "is parallel to the finger-base direction");
  }
}

TEST(GestureLang, FixedSuffixErrors) {
  {  // a misspelt suffix, reported at the colon
    SynthError e = parseError("GESTURE a\n" + frame("stroke_end", "ARM XC:fixd YCC ZMiddle\n"));
    EXPECT_EQ(e.location().line, 4);
    EXPECT_EQ(e.location().column, 7);
    EXPECT_TRUE(contains(e.what(), "unknown modifier ':fixd' on 'XC' (expected ':fixed')"))
        << e.what();
  }
  {  // :fixed on an unknown sector token names the token
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "ARM XQ:fixed YCC ZMiddle\n"), 4,
                         "unknown X sector 'XQ'");
  }
  {  // :fixed on an unknown hand form
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "HAND form_claw:fixed\n"), 5,
                         "unknown hand form 'form_claw'");
  }
  {  // :fixed on the thumb
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end", kPose + "HAND form_open thumb_over:fixed\n"), 5,
        "':fixed' on the thumb form 'thumb_over'");
  }
  {  // :fixed on a keyword or a frame type
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "ADDNOISE:fixed\n"), 5,
                         "unknown keyword 'ADDNOISE:fixed'");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\nSTARTFRAME\nFRAMETYPE stroke_end:fixed\n" + kPose + "ENDFRAME\n", 3,
        "unknown frame type 'stroke_end:fixed'");
  }
  {  // :fixed on an unknown wrist direction / on a SWIVEL number
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end", kPose + "WRIST FBAway PalmSky:fixed\n"), 5,
        "unknown palm direction 'PalmSky'");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", kPose + "SWIVEL 0.5:fixed\n"), 5,
                         "bad number '0.5:fixed' in SWIVEL");
  }
  {  // a suffix on POSITION other than :fixed
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "POSITION 0.1:free 0 0.3\n"), 4,
                         "unknown modifier ':free'");
  }
}

TEST(GestureLang, HandBlockErrors) {
  {  // RIGHT in a one-handed gesture
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end", "RIGHT\n" + kPose), 4,
                         "RIGHT is only allowed in a two-handed gesture");
  }
  {  // LEFT in a HANDS left gesture
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS left\n" + frame("stroke_end", "LEFT\n" + kPose), 5,
                         "LEFT is only allowed in a two-handed gesture");
  }
  {  // LEFT in a mirrored gesture
    EXPECT_GESTURE_ERROR(
        "GESTURE a\nHANDS both\nSYMMETRY mirror\n" + frame("stroke_end", kPose + "LEFT\n" + kPose),
        7, "with SYMMETRY mirror a frame gives the right hand only");
  }
  {  // a hand missing in a two-handed frame: reported at ENDFRAME
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS both\n" + frame("stroke_end", "RIGHT\n" + kPose), 7,
                         "frame has no LEFT block (expected LEFT before ENDFRAME");
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS both\n" + frame("stroke_end", "LEFT\n" + kPose), 7,
                         "frame has no RIGHT block");
  }
  {  // the second frame leaves a hand out (blocks are needed in every frame, even if empty)
    std::string both = "RIGHT\n" + kPose + "LEFT\n" + kPose;
    EXPECT_GESTURE_ERROR(
        "GESTURE a\nHANDS both\n" + frame("stroke_start", both) + frame("stroke_end", "RIGHT\n"),
        13, "frame has no LEFT block");
  }
  {  // pose lines before RIGHT/LEFT
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS both\n" + frame("stroke_end", kPose + "RIGHT\n" + kPose),
                         5, "ARM before RIGHT or LEFT");
  }
  {  // duplicate RIGHT block
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS both\n" +
                             frame("stroke_end", "RIGHT\n" + kPose + "LEFT\n" + kPose + "RIGHT\n"),
                         9, "duplicate RIGHT block in this frame (first at line 5)");
  }
  {  // the left hand's first block has no ARM
    EXPECT_GESTURE_ERROR("GESTURE a\nHANDS both\n" +
                             frame("stroke_end", "RIGHT\n" + kPose + "LEFT\nHAND form_fist\n"),
                         7, "first frame of the left hand has no ARM");
  }
}

TEST(GestureLang, ValidationErrors) {
  {  // no stroke_end: reported at the GESTURE line
    EXPECT_GESTURE_ERROR("# c\nGESTURE a\n" + frame("stroke_start") + frame("stroke"), 2,
                         "has no stroke_end frame");
  }
  {  // frames out of phase order: reported at the offending FRAMETYPE
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end") + frame("stroke_start"), 7,
                         "frame type 'stroke_start' out of phase order after 'stroke_end'");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_start") + frame("preparation") + frame("stroke_end"), 7,
        "'preparation' out of phase order after 'stroke_start'");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_end") + frame("retraction") + frame("post_stroke_hold"), 11,
        "'post_stroke_hold' out of phase order after 'retraction'");
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke") + frame("stroke_start") + frame("stroke_end"), 7,
        "'stroke_start' out of phase order after 'stroke'");
  }
  {  // two stroke_start / two stroke_end
    EXPECT_GESTURE_ERROR(
        "GESTURE a\n" + frame("stroke_start") + frame("stroke_start") + frame("stroke_end"), 7,
        "second stroke_start (first at line 3");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end") + frame("stroke_end"), 7,
                         "second stroke_end (first at line 3");
  }
  {  // rest frames mixed with other frame types
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("stroke_end") + frame("rest"), 7,
                         "'rest' frame in a gesture with other frame types");
    EXPECT_GESTURE_ERROR("GESTURE a\n" + frame("rest") + frame("stroke_end"), 3,
                         "'rest' frame in a gesture with other frame types");
  }
}

TEST(GestureLang, DocumentationExamplesParse) {
  // Every ```text block of docs/gesture-language.md that starts with GESTURE is a valid gesture.
  const std::string doc = test_data::sourcePath("docs/gesture-language.md");
  std::ifstream in(doc);
  if (!in) GTEST_SKIP() << "no " << doc << " under this data root";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  int examples = 0;
  for (std::size_t pos = 0; (pos = text.find("```text\n", pos)) != std::string::npos;) {
    pos += 8;
    std::size_t end = text.find("```", pos);
    ASSERT_NE(end, std::string::npos);
    std::string block = text.substr(pos, end - pos);
    pos = end + 3;
    if (block.rfind("GESTURE ", 0) != 0) continue;
    SCOPED_TRACE(block);
    EXPECT_NO_THROW(parseGesture(block, "doc"));
    ++examples;
  }
  EXPECT_GE(examples, 5);
}

TEST(GestureLang, LoadGestureMissingFileNamesThePath) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "gesturelab_no_such_dir/none.gesture").string();
  const SynthError e = expectSynthError([&] { loadGesture(path); }, path);
  EXPECT_TRUE(contains(e.what(), path)) << e.what();
  EXPECT_EQ(e.location().file, path);
}

TEST(GestureLang, LoadGestureErrorsNameTheFile) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gesturelab_gesture_lang_test_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bad.gesture").string();
  {
    std::ofstream out(path);
    out << "GESTURE bad\nSTARTFRAME\nFRAMETYPE stroke_end\nARM XC YCC ZMid\nENDFRAME\n";
  }
  const SynthError e = expectSynthError([&] { loadGesture(path); }, path);
  EXPECT_EQ(e.location().file, path);
  EXPECT_EQ(e.location().line, 4);
  EXPECT_TRUE(contains(e.what(), path + ":4:12: unknown Z sector 'ZMid'")) << e.what();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gesturelab::synth
