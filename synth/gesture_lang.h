// The keyframe gesture specification language of §5.2 (Fig. 3): a gesture is a sequence of key
// poses grouped into McNeill's phases, each pose giving wrist location (McNeill sectors), hand
// shape and wrist orientation; `:fixed` marks features that expressivity must not change.
// The grammar is documented in docs/gesture-language.md.
#pragma once

#include <array>
#include <glm/vec3.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "synth/error.h"

namespace gesturelab::synth {

enum class FrameType {
  Preparation,
  PreStrokeHold,
  StrokeStart,
  Stroke,  // an intermediate key pose inside a (curved) stroke
  StrokeEnd,
  PostStrokeHold,
  Retraction,
  Rest,  // a rest pose (lexicon rest files only)
};
std::string_view toString(FrameType t);
// The inverse of toString(FrameType); nullopt for anything else (case-sensitive).
std::optional<FrameType> parseFrameType(std::string_view token);

// McNeill gesture-space sectors (McNeill 1992). X is lateral and mirrored per hand: EP is the
// extreme periphery on the hand's own side, OppC the centre on the opposite side.
enum class SectorX { EP, P, C, CC, OppC };
enum class SectorY { UpperEP, UpperP, UpperC, CC, LowerC, LowerP, LowerEP };
enum class SectorZ { Near, Middle, Far };

struct ArmSpec {
  SectorX x = SectorX::C;
  SectorY y = SectorY::CC;
  SectorZ z = SectorZ::Middle;
  bool x_fixed = false, y_fixed = false, z_fixed = false;
  // `POSITION dx dy dz`: an explicit point in metres relative to the solar plexus, dx towards
  // the hand's own side (used by rest poses). When set, the sector tokens are ignored.
  std::optional<glm::dvec3> position;
};

enum class HandForm { Open, Flat, Fist, Index, Cup, Pinch, Thumb };
enum class ThumbForm { Default, Away, Over };

struct HandSpec {
  HandForm form = HandForm::Open;
  ThumbForm thumb = ThumbForm::Default;
  bool fixed = false;  // `form_x:fixed`: power does not close this hand
};

// Per-finger flexion for a hand shape, 0 = straight .. 1 = fully curled, order
// thumb, index, middle, ring, little.
using FingerCurl = std::array<double, 5>;
FingerCurl fingerCurl(const HandSpec& hand);

// Directions in the agent's frame, interpreted per hand: Inwards = towards the body midline,
// Outwards = towards the hand's own side, Away = towards the listener (+z), Towards = towards
// the agent's body (-z).
enum class Direction { Up, Down, Inwards, Outwards, Away, Towards };

struct WristSpec {
  Direction finger_base = Direction::Away;  // `FB<dir>` (the paper's `FBIInwards` is accepted)
  Direction palm = Direction::Inwards;      // `Palm<dir>`
  bool fixed = false;
};

struct HandPose {
  ArmSpec arm;
  HandSpec hand;
  WristSpec wrist;
  bool add_noise = false;  // ADDNOISE: smooth seeded noise during holds
  // Optional elbow swivel angle for this pose (`SWIVEL rad`), measured from the elbow hanging
  // straight down; unset = the agent profile's default.
  std::optional<double> swivel;
};

struct KeyFrame {
  FrameType type = FrameType::Stroke;
  std::optional<HandPose> right, left;  // which hands this frame moves
  SourceLocation loc;                   // STARTFRAME line
};

enum class Handedness { Right, Left, Both };

struct GesturePrototype {
  std::string name;
  Handedness hands = Handedness::Right;
  std::vector<KeyFrame> frames;  // in order; validated (see parseGesture)
  SourceLocation loc;
  // `SYMMETRY mirror` (HANDS both only): the file gave the right hand and every left pose is a
  // copy of it (sectors, directions and POSITION dx are per hand, so the copy is the mirror).
  bool mirrored = false;

  // Index range [first, last] of the stroke frames (stroke_start .. stroke_end).
  // strokeBegin(): the stroke_start frame; without one the first `stroke` frame; without either
  // the frame before the stroke_end (the pose the stroke moves from), or the stroke_end itself
  // when it is the first frame. strokeEnd(): the stroke_end frame. Both are -1 for a rest
  // gesture (only `rest` frames). docs/gesture-language.md, "Validation".
  int strokeBegin() const;
  int strokeEnd() const;
  bool isRest() const;  // every frame is a `rest` frame (and there is at least one)
};

// Parses one gesture definition. Validation: at least one stroke_end; frame types in phase order
// (preparation < pre_stroke_hold < stroke_start <= stroke < stroke_end < post_stroke_hold <
// retraction); every frame defines each hand the gesture uses (after mirroring). Errors name
// file:line and the expected token.
// Precisely (docs/gesture-language.md): frame types never go back in that order; preparation,
// pre_stroke_hold, stroke, post_stroke_hold and retraction may repeat (multi-key paths), while
// stroke_start appears at most once and stroke_end exactly once; `rest` frames only in a gesture
// made of nothing else (which then needs no stroke_end). Omitted ARM/HAND/WRIST/SWIVEL lines
// inherit from the previous frame of the same hand (the first frame needs ARM or POSITION).
GesturePrototype parseGesture(std::string_view text, const std::string& file = "");
GesturePrototype loadGesture(const std::string& path);

// The file tokens for the enums, as the gesture language spells them: "XC", "YUpperC", "ZMiddle",
// "form_open", "thumb_default", "Up" (without the FB/Palm prefix), "right"/"left"/"both".
std::string_view tokenName(SectorX x);
std::string_view tokenName(SectorY y);
std::string_view tokenName(SectorZ z);
std::string_view tokenName(HandForm f);
std::string_view tokenName(ThumbForm t);
std::string_view tokenName(Direction d);
std::string_view tokenName(Handedness h);

}  // namespace gesturelab::synth
