// The gesture specification language of §5.2 (Fig. 3), extended as documented in
// docs/gesture-language.md: a line-based keyframe format; `#` starts a comment; tokens are
// case-sensitive and separated by blanks.
#include "synth/gesture_lang.h"

#include <charconv>
#include <cmath>
#include <iterator>
#include <numbers>
#include <sstream>
#include <utility>

#include "synth/file_io.h"
#include "synth/gesture_lang_tokens.h"

namespace gesturelab::synth {

namespace {

// ---------------------------------------------------------------------------------------------
// Parser state.

// One hand's lines inside one frame.
struct Block {
  bool present = false;
  int line = 0, column = 0;  // where the block starts (STARTFRAME, or its RIGHT/LEFT line)
  std::optional<ArmSpec> arm;
  std::optional<HandSpec> hand;
  std::optional<WristSpec> wrist;
  std::optional<double> swivel;
  bool noise = false;
  // Lines of the keywords already seen in this block (for duplicate errors); 0 = not seen.
  int arm_line = 0, hand_line = 0, wrist_line = 0, swivel_line = 0, noise_line = 0;
};

struct OpenFrame {
  int line = 0;
  std::optional<FrameType> type;
  int type_line = 0, type_column = 0;
  Block blocks[2];   // 0 right, 1 left
  int current = -1;  // block the pose lines go to; -1 = none chosen yet (two-handed)
};

// Where each frame's FRAMETYPE token was, for the post-parse ordering checks.
struct TypeLoc {
  int line = 0, column = 0;
};

class Parser {
 public:
  Parser(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  GesturePrototype run();

 private:
  [[noreturn]] void fail(int line, int column, const std::string& message) const {
    throw SynthError(SourceLocation{file_, line, column}, message);
  }
  [[noreturn]] void fail(const Line& l, const Token& t, const std::string& message) const {
    fail(l.number, t.column, message);
  }

  void header(const Line& l);
  void startFrame(const Line& l);
  void frameLine(const Line& l);
  void frameType(const Line& l);
  void handBlock(const Line& l);
  void armSectors(const Line& l);
  void armPosition(const Line& l);
  void handShape(const Line& l);
  void wristDirections(const Line& l);
  void swivelAngle(const Line& l);
  void addNoise(const Line& l);
  void endFrame(const Line& l);
  void validate();

  void expectCount(const Line& l, std::size_t n, const std::string& what) const;
  Suffixed suffixed(const Line& l, const Token& t) const;
  double number(const Line& l, const Token& t, std::string_view what) const;
  Block& block(const Line& l);
  // Each pose keyword once per hand and frame: fails at the line's keyword when `first_line` is
  // already set (naming that line), else records this line in it.
  void claim(const Line& l, int& first_line, std::string_view what) const;
  // The value `name` has in `table`; else fails at `t`: "unknown WHAT 'name' (expected ...)".
  template <typename E, std::size_t N>
  E tokenValue(const Line& l, const Token& t, std::string_view name, const Entry<E> (&table)[N],
               std::string_view what) const {
    if (const std::optional<E> v = lookup(table, name)) return *v;
    fail(l, t,
         "unknown " + std::string(what) + " '" + std::string(name) + "' (expected " +
             alternatives(table) + ")");
  }
  bool twoHandedBlocks() const { return proto_.hands == Handedness::Both && !proto_.mirrored; }

  std::string_view text_;
  std::string file_;
  GesturePrototype proto_;
  bool have_name_ = false, have_hands_ = false, have_symmetry_ = false;
  int hands_line_ = 0, symmetry_line_ = 0, symmetry_column_ = 0;
  bool header_done_ = false;
  bool in_frame_ = false;
  OpenFrame frame_;
  std::optional<HandPose> previous_[2];  // last resolved pose per hand (for inheritance)
  std::vector<TypeLoc> type_locs_;
};

void Parser::expectCount(const Line& l, std::size_t n, const std::string& what) const {
  if (l.tokens.size() - 1 != n) {
    std::ostringstream m;
    m << l.tokens[0].text << " expects " << what << ", got " << (l.tokens.size() - 1)
      << (l.tokens.size() - 1 == 1 ? " token" : " tokens");
    fail(l, l.tokens[0], m.str());
  }
}

void Parser::claim(const Line& l, int& first_line, std::string_view what) const {
  if (first_line != 0) {
    fail(l, l.tokens[0],
         "duplicate " + std::string(what) + " for this hand in this frame (first at line " +
             std::to_string(first_line) + ")");
  }
  first_line = l.number;
}

Suffixed Parser::suffixed(const Line& l, const Token& t) const {
  Suffixed s{t.text, false};
  if (std::size_t colon = t.text.find(':'); colon != std::string_view::npos) {
    std::string_view suffix = t.text.substr(colon);
    s.base = t.text.substr(0, colon);
    if (suffix != ":fixed")
      fail(l.number, t.column + static_cast<int>(colon),
           "unknown modifier '" + std::string(suffix) + "' on '" + std::string(s.base) +
               "' (expected ':fixed')");
    s.fixed = true;
  }
  return s;
}

double Parser::number(const Line& l, const Token& t, std::string_view what) const {
  double v = 0.0;
  std::string_view s = t.text;
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (!s.empty() && s.front() == '+') ++first;  // from_chars does not take a leading '+'
  auto [ptr, ec] = std::from_chars(first, last, v);
  if (s.empty() || ec != std::errc() || ptr != last || !std::isfinite(v))
    fail(l, t,
         "bad number '" + std::string(s) + "' in " + std::string(what) +
             " (expected a decimal number such as 0.25)");
  return v;
}

Block& Parser::block(const Line& l) {
  if (frame_.current < 0)
    fail(l, l.tokens[0],
         std::string(l.tokens[0].text) +
             " before RIGHT or LEFT (expected RIGHT or LEFT first: in a two-handed gesture without "
             "SYMMETRY mirror each hand's lines follow its RIGHT or LEFT line)");
  return frame_.blocks[frame_.current];
}

void Parser::header(const Line& l) {
  const Token& kw = l.tokens[0];
  if (header_done_)
    fail(l, kw,
         std::string(kw.text) +
             " after the first frame (expected header lines GESTURE, HANDS and "
             "SYMMETRY before the first STARTFRAME)");
  if (kw.text == "GESTURE") {
    if (have_name_) fail(l, kw, "duplicate GESTURE (a file defines one gesture)");
    expectCount(l, 1, "one name (GESTURE <name>)");
    std::string_view name = l.tokens[1].text;
    for (char c : name) {
      bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                c == '_' || c == '-' || c == '.';
      if (!ok)
        fail(l, l.tokens[1],
             "bad gesture name '" + std::string(name) +
                 "' (expected letters, digits, '_', '-' or '.')");
    }
    proto_.name = std::string(name);
    proto_.loc = SourceLocation{file_, l.number, kw.column};
    have_name_ = true;
  } else if (kw.text == "HANDS") {
    if (have_hands_)
      fail(l, kw, "duplicate HANDS (first given at line " + std::to_string(hands_line_) + ")");
    expectCount(l, 1, "one of " + alternatives(kHandedness));
    auto h = lookup(kHandedness, l.tokens[1].text);
    if (!h)
      fail(l, l.tokens[1],
           "unknown HANDS value '" + std::string(l.tokens[1].text) + "' (expected " +
               alternatives(kHandedness) + ")");
    proto_.hands = *h;
    have_hands_ = true;
    hands_line_ = l.number;
  } else if (kw.text == "SYMMETRY") {
    if (have_symmetry_)
      fail(l, kw,
           "duplicate SYMMETRY (first given at line " + std::to_string(symmetry_line_) + ")");
    expectCount(l, 1, "one value (SYMMETRY mirror)");
    if (l.tokens[1].text != "mirror")
      fail(l, l.tokens[1],
           "unknown SYMMETRY value '" + std::string(l.tokens[1].text) + "' (expected mirror)");
    proto_.mirrored = true;
    have_symmetry_ = true;
    symmetry_line_ = l.number;
    symmetry_column_ = kw.column;
  }
}

void Parser::startFrame(const Line& l) {
  const Token& kw = l.tokens[0];
  if (in_frame_)
    fail(l, kw,
         "STARTFRAME inside the frame started at line " + std::to_string(frame_.line) +
             " (expected ENDFRAME first)");
  if (!header_done_) {
    if (!have_name_)
      fail(l, kw, "missing GESTURE header (expected 'GESTURE <name>' before the first STARTFRAME)");
    if (proto_.mirrored && proto_.hands != Handedness::Both)
      fail(symmetry_line_, symmetry_column_,
           "SYMMETRY mirror needs a two-handed gesture (expected HANDS both)");
    header_done_ = true;
  }
  expectCount(l, 0, "no arguments");
  in_frame_ = true;
  frame_ = OpenFrame{};
  frame_.line = l.number;
  // One-handed and mirrored gestures: the pose lines describe the one hand given.
  if (!twoHandedBlocks()) {
    frame_.current = proto_.hands == Handedness::Left ? 1 : 0;
    frame_.blocks[frame_.current].present = true;
    frame_.blocks[frame_.current].line = l.number;
    frame_.blocks[frame_.current].column = kw.column;
  }
}

// FRAMETYPE <type>: the frame type (once per frame).
void Parser::frameType(const Line& l) {
  const Token& kw = l.tokens[0];
  if (frame_.type)
    fail(l, kw,
         "duplicate FRAMETYPE in this frame (first at line " + std::to_string(frame_.type_line) +
             ")");
  expectCount(l, 1, "one frame type");
  auto t = lookup(kFrameTypes, l.tokens[1].text);
  if (!t)
    fail(l, l.tokens[1],
         "unknown frame type '" + std::string(l.tokens[1].text) + "' (expected " +
             alternatives(kFrameTypes) + ")");
  frame_.type = *t;
  frame_.type_line = l.number;
  frame_.type_column = l.tokens[1].column;
}

// RIGHT / LEFT: starts the block of that hand (two-handed gestures without SYMMETRY
// mirror only; once per hand and frame).
void Parser::handBlock(const Line& l) {
  const Token& kw = l.tokens[0];
  std::string_view k = kw.text;
  if (!twoHandedBlocks()) {
    std::string why = proto_.hands != Handedness::Both
                          ? "in a one-handed gesture (HANDS " +
                                std::string(nameOf(kHandedness, proto_.hands)) +
                                ") the frame lines describe that hand"
                          : "with SYMMETRY mirror a frame gives the right hand only and the "
                            "left mirrors it";
    fail(l, kw,
         std::string(k) +
             " is only allowed in a two-handed gesture (HANDS both without "
             "SYMMETRY mirror); " +
             why);
  }
  expectCount(l, 0, "no arguments");
  int side = k == "RIGHT" ? 0 : 1;
  Block& b = frame_.blocks[side];
  if (b.present)
    fail(l, kw,
         "duplicate " + std::string(k) + " block in this frame (first at line " +
             std::to_string(b.line) + ")");
  b.present = true;
  b.line = l.number;
  b.column = kw.column;
  frame_.current = side;
}

// ARM <X> <Y> <Z>: the wrist target as McNeill sectors, each optionally :fixed.
void Parser::armSectors(const Line& l) {
  Block& b = block(l);
  claim(l, b.arm_line, "ARM/POSITION");
  expectCount(l, 3, "3 sector tokens (ARM <X> <Y> <Z>)");
  ArmSpec arm;
  Suffixed x = suffixed(l, l.tokens[1]), y = suffixed(l, l.tokens[2]), z = suffixed(l, l.tokens[3]);
  arm.x = tokenValue(l, l.tokens[1], x.base, kSectorX, "X sector");
  arm.y = tokenValue(l, l.tokens[2], y.base, kSectorY, "Y sector");
  arm.z = tokenValue(l, l.tokens[3], z.base, kSectorZ, "Z sector");
  arm.x_fixed = x.fixed;
  arm.y_fixed = y.fixed;
  arm.z_fixed = z.fixed;
  b.arm = arm;
}

// POSITION <dx> <dy> <dz>: the wrist target in metres from the solar plexus, each optionally
// :fixed (one of ARM/POSITION per hand and frame).
void Parser::armPosition(const Line& l) {
  Block& b = block(l);
  claim(l, b.arm_line, "ARM/POSITION");
  expectCount(l, 3, "3 numbers (POSITION <dx> <dy> <dz>, metres from the solar plexus)");
  ArmSpec arm;
  glm::dvec3 p{0.0};
  bool* fixed[3] = {&arm.x_fixed, &arm.y_fixed, &arm.z_fixed};
  for (int i = 0; i < 3; ++i) {
    const Token& t = l.tokens[static_cast<std::size_t>(i) + 1];
    Suffixed s = suffixed(l, t);
    Token base{s.base, t.column};
    p[i] = number(l, base, "POSITION");
    *fixed[i] = s.fixed;
  }
  arm.position = p;
  b.arm = arm;
}

// HAND <form>[:fixed] [<thumb>]: the hand shape.
void Parser::handShape(const Line& l) {
  Block& b = block(l);
  claim(l, b.hand_line, "HAND");
  if (l.tokens.size() != 2 && l.tokens.size() != 3) {
    std::ostringstream m;
    m << "HAND expects a hand form and an optional thumb form (HAND <form>[:fixed] [<thumb>]), "
         "got "
      << (l.tokens.size() - 1) << (l.tokens.size() - 1 == 1 ? " token" : " tokens");
    fail(l, l.tokens[0], m.str());
  }
  HandSpec hand;
  Suffixed f = suffixed(l, l.tokens[1]);
  hand.form = tokenValue(l, l.tokens[1], f.base, kHandForms, "hand form");
  hand.fixed = f.fixed;
  if (l.tokens.size() == 3) {
    const Token& t = l.tokens[2];
    if (t.text.find(':') != std::string_view::npos) {
      Suffixed s = suffixed(l, t);  // rejects anything but ':fixed'
      fail(l, t,
           "':fixed' on the thumb form '" + std::string(s.base) +
               "' (expected it on the hand form, e.g. form_index:fixed)");
    }
    hand.thumb = tokenValue(l, t, t.text, kThumbForms, "thumb form");
  }
  b.hand = hand;
}

// WRIST FB<dir> Palm<dir>: finger-base and palm directions, perpendicular to each other.
void Parser::wristDirections(const Line& l) {
  Block& b = block(l);
  claim(l, b.wrist_line, "WRIST");
  expectCount(l, 2, "2 tokens (WRIST FB<dir> Palm<dir>)");
  WristSpec w;
  Suffixed fb = suffixed(l, l.tokens[1]), palm = suffixed(l, l.tokens[2]);
  std::optional<Direction> d;
  if (fb.base == "FBIInwards") {
    d = Direction::Inwards;  // the spelling of the paper's Fig. 3
  } else if (fb.base.substr(0, 2) == "FB") {
    d = lookup(kDirections, fb.base.substr(2));
  }
  if (!d)
    fail(l, l.tokens[1],
         "unknown finger-base direction '" + std::string(fb.base) + "' (expected " +
             alternatives(kDirections, "FB") + ")");
  w.finger_base = *d;
  d.reset();
  if (palm.base.substr(0, 4) == "Palm") d = lookup(kDirections, palm.base.substr(4));
  if (!d)
    fail(l, l.tokens[2],
         "unknown palm direction '" + std::string(palm.base) + "' (expected " +
             alternatives(kDirections, "Palm") + ")");
  w.palm = *d;
  if (axisOf(w.palm) == axisOf(w.finger_base))
    fail(l, l.tokens[2],
         "palm direction '" + std::string(palm.base) +
             "' is parallel to the finger-base direction '" + std::string(fb.base) +
             "' (expected a palm direction perpendicular to the fingers)");
  w.fixed = fb.fixed || palm.fixed;
  b.wrist = w;
}

// SWIVEL <radians>: the elbow swivel, in [0, pi/2] (0 = elbow hanging straight down).
void Parser::swivelAngle(const Line& l) {
  Block& b = block(l);
  claim(l, b.swivel_line, "SWIVEL");
  expectCount(l, 1, "one angle in radians (SWIVEL <radians>)");
  double v = number(l, l.tokens[1], "SWIVEL");
  // §5.3: θ is measured from the elbow hanging straight down and the spc formula clamps it to
  // [0, π/2]; a prototype outside that range could not be expanded meaningfully.
  if (v < 0.0 || v > std::numbers::pi / 2 + 1e-12)
    fail(l, l.tokens[1],
         "SWIVEL " + std::string(l.tokens[1].text) +
             " out of range (expected radians in [0, 1.5708], 0 = elbow hanging straight down)");
  b.swivel = v;
}

// ADDNOISE: noise on the segment from this key to the next.
void Parser::addNoise(const Line& l) {
  Block& b = block(l);
  claim(l, b.noise_line, "ADDNOISE");
  expectCount(l, 0, "no arguments");
  b.noise = true;
}

// One line inside STARTFRAME .. ENDFRAME: dispatches on the keyword group.
void Parser::frameLine(const Line& l) {
  const Token& kw = l.tokens[0];
  std::string_view k = kw.text;
  if (k == "FRAMETYPE") {
    frameType(l);
  } else if (k == "RIGHT" || k == "LEFT") {
    handBlock(l);
  } else if (k == "ARM") {
    armSectors(l);
  } else if (k == "POSITION") {
    armPosition(l);
  } else if (k == "HAND") {
    handShape(l);
  } else if (k == "WRIST") {
    wristDirections(l);
  } else if (k == "SWIVEL") {
    swivelAngle(l);
  } else if (k == "ADDNOISE") {
    addNoise(l);
  } else if (k == "GESTURE" || k == "HANDS" || k == "SYMMETRY") {
    fail(l, kw,
         std::string(k) + " inside a frame (expected header lines before the first STARTFRAME)");
  } else {
    fail(l, kw,
         "unknown keyword '" + std::string(k) +
             "' in a frame (expected FRAMETYPE, ARM, POSITION, HAND, WRIST, SWIVEL, ADDNOISE, "
             "RIGHT, LEFT or ENDFRAME)");
  }
}

void Parser::endFrame(const Line& l) {
  const Token& kw = l.tokens[0];
  if (!in_frame_) fail(l, kw, "ENDFRAME without a frame (expected STARTFRAME first)");
  expectCount(l, 0, "no arguments");
  in_frame_ = false;
  if (!frame_.type)
    fail(frame_.line, 0,
         "frame has no FRAMETYPE (expected FRAMETYPE " + alternatives(kFrameTypes) +
             " before ENDFRAME at line " + std::to_string(l.number) + ")");

  KeyFrame kf;
  kf.type = *frame_.type;
  kf.loc = SourceLocation{file_, frame_.line, 0};

  bool uses[2] = {proto_.hands != Handedness::Left, proto_.hands != Handedness::Right};
  if (proto_.mirrored) uses[1] = false;  // the left is filled in from the right below
  for (int side = 0; side < 2; ++side) {
    if (!uses[side]) continue;
    const char* name = side == 0 ? "RIGHT" : "LEFT";
    const char* hand_name = side == 0 ? "right" : "left";
    Block& b = frame_.blocks[side];
    if (!b.present)
      fail(l, kw,
           std::string("frame has no ") + name + " block (expected " + name +
               " before ENDFRAME: a HANDS both gesture without SYMMETRY mirror describes both "
               "hands in every frame)");
    HandPose pose;
    const std::optional<HandPose>& prev = previous_[side];
    if (b.arm) {
      pose.arm = *b.arm;
    } else if (prev) {
      pose.arm = prev->arm;
    } else {
      fail(
          b.line, b.column,
          std::string("first frame of the ") + hand_name +
              " hand has no ARM (expected ARM <X> <Y> <Z> or POSITION <dx> <dy> <dz>; later frames "
              "may leave it out and keep the previous one)");
    }
    pose.hand = b.hand ? *b.hand : (prev ? prev->hand : HandSpec{});
    pose.wrist = b.wrist ? *b.wrist : (prev ? prev->wrist : WristSpec{});
    pose.swivel = b.swivel ? b.swivel : (prev ? prev->swivel : std::nullopt);
    pose.add_noise = b.noise;  // per frame, not inherited
    previous_[side] = pose;
    (side == 0 ? kf.right : kf.left) = pose;
  }
  if (proto_.mirrored) kf.left = kf.right;  // X sectors, directions and dx are per hand
  proto_.frames.push_back(std::move(kf));
  type_locs_.push_back({frame_.type_line, frame_.type_column});
}

void Parser::validate() {
  const auto& frames = proto_.frames;
  if (frames.empty())
    fail(proto_.loc.line, proto_.loc.column,
         "gesture '" + proto_.name + "' has no frames (expected STARTFRAME ... ENDFRAME)");

  // Rest gestures: only rest frames, no stroke needed.
  int first_rest = -1, first_other = -1;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].type == FrameType::Rest) {
      if (first_rest < 0) first_rest = static_cast<int>(i);
    } else if (first_other < 0) {
      first_other = static_cast<int>(i);
    }
  }
  if (first_rest >= 0 && first_other >= 0) {
    const TypeLoc& at = type_locs_[static_cast<std::size_t>(first_rest)];
    fail(at.line, at.column,
         "'rest' frame in a gesture with other frame types (expected rest frames only in a rest "
         "gesture, one made of nothing but rest frames)");
  }
  if (first_rest >= 0) return;

  // Phase order. Frame types never go back; stroke_start at most once, stroke_end exactly once.
  int stroke_start_line = 0, stroke_end_line = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameType t = frames[i].type;
    const TypeLoc& at = type_locs_[i];
    if (i > 0) {
      FrameType p = frames[i - 1].type;
      if (phaseRank(t) < phaseRank(p))
        fail(at.line, at.column,
             "frame type '" + std::string(toString(t)) + "' out of phase order after '" +
                 std::string(toString(p)) +
                 "' (expected the order preparation, pre_stroke_hold, stroke_start, stroke, "
                 "stroke_end, post_stroke_hold, retraction)");
    }
    if (t == FrameType::StrokeStart) {
      if (stroke_start_line)
        fail(at.line, at.column,
             "second stroke_start (first at line " + std::to_string(stroke_start_line) +
                 "; expected one stroke_start, with `stroke` frames for a curved stroke)");
      stroke_start_line = at.line;
    }
    if (t == FrameType::StrokeEnd) {
      if (stroke_end_line)
        fail(at.line, at.column,
             "second stroke_end (first at line " + std::to_string(stroke_end_line) +
                 "; expected one stroke_end, with `stroke` frames for a curved stroke)");
      stroke_end_line = at.line;
    }
  }
  if (!stroke_end_line)
    fail(proto_.loc.line, proto_.loc.column,
         "gesture '" + proto_.name +
             "' has no stroke_end frame (expected a frame with FRAMETYPE stroke_end: the stroke "
             "end is what synchronises with speech)");
}

GesturePrototype Parser::run() {
  std::vector<Line> lines = splitLines(text_);
  for (const Line& l : lines) {
    std::string_view k = l.tokens[0].text;
    if (k == "STARTFRAME") {
      startFrame(l);
    } else if (k == "ENDFRAME") {
      endFrame(l);
    } else if (in_frame_) {
      frameLine(l);
    } else if (k == "GESTURE" || k == "HANDS" || k == "SYMMETRY") {
      header(l);
    } else if (k == "FRAMETYPE" || k == "ARM" || k == "POSITION" || k == "HAND" || k == "WRIST" ||
               k == "SWIVEL" || k == "ADDNOISE" || k == "RIGHT" || k == "LEFT") {
      fail(l, l.tokens[0], std::string(k) + " outside a frame (expected STARTFRAME first)");
    } else {
      fail(l, l.tokens[0],
           "unknown keyword '" + std::string(k) +
               (header_done_ ? "' (expected STARTFRAME)"
                             : "' (expected GESTURE, HANDS, SYMMETRY or STARTFRAME)"));
    }
  }
  if (in_frame_)
    fail(frame_.line, 0,
         "frame started here is never closed (expected ENDFRAME before the end of the file)");
  if (!have_name_)
    fail(lines.empty() ? 1 : lines.front().number, lines.empty() ? 0 : 1,
         "missing GESTURE header (expected 'GESTURE <name>' as the first line)");
  validate();
  return std::move(proto_);
}

}  // namespace

// -----------------------------------------------------------------------------------------------

std::string_view toString(FrameType t) { return nameOf(kFrameTypes, t); }
std::optional<FrameType> parseFrameType(std::string_view token) {
  return lookup(kFrameTypes, token);
}

std::string_view tokenName(SectorX x) { return nameOf(kSectorX, x); }
std::string_view tokenName(SectorY y) { return nameOf(kSectorY, y); }
std::string_view tokenName(SectorZ z) { return nameOf(kSectorZ, z); }
std::string_view tokenName(HandForm f) { return nameOf(kHandForms, f); }
std::string_view tokenName(ThumbForm t) { return nameOf(kThumbForms, t); }
std::string_view tokenName(Direction d) { return nameOf(kDirections, d); }
std::string_view tokenName(Handedness h) { return nameOf(kHandedness, h); }

FingerCurl fingerCurl(const HandSpec& hand) {
  // Flexion per finger (thumb, index, middle, ring, little), 0 straight .. 1 fully curled,
  // indexed by HandForm. docs/gesture-language.md, "Finger flexion of the hand forms".
  static constexpr FingerCurl kTable[] = {
      {0.05, 0.05, 0.05, 0.05, 0.05},  // form_open: relaxed, slightly bent
      {0.0, 0.0, 0.0, 0.0, 0.0},       // form_flat: all straight
      {0.8, 1.0, 1.0, 1.0, 1.0},       // form_fist: the thumb wraps the fingers
      {0.7, 0.0, 0.95, 0.95, 0.95},    // form_index: pointing
      {0.35, 0.35, 0.35, 0.35, 0.35},  // form_cup: holding a ball
      {0.6, 0.6, 0.2, 0.2, 0.2},       // form_pinch: thumb meets index
      {0.0, 1.0, 1.0, 1.0, 1.0},       // form_thumb: thumb up, fingers curled
  };
  static_assert(std::size(kTable) == static_cast<std::size_t>(HandForm::Thumb) + 1);
  FingerCurl c = kTable[static_cast<std::size_t>(hand.form)];
  if (hand.thumb == ThumbForm::Away) c[0] = 0.0;  // thumb spread out straight
  if (hand.thumb == ThumbForm::Over) c[0] = 0.9;  // thumb folded over the palm
  return c;
}

int GesturePrototype::strokeEnd() const {
  for (std::size_t i = 0; i < frames.size(); ++i)
    if (frames[i].type == FrameType::StrokeEnd) return static_cast<int>(i);
  return -1;
}

int GesturePrototype::strokeBegin() const {
  int end = strokeEnd();
  if (end < 0) return -1;
  for (int i = 0; i <= end; ++i)
    if (frames[static_cast<std::size_t>(i)].type == FrameType::StrokeStart) return i;
  for (int i = 0; i <= end; ++i)
    if (frames[static_cast<std::size_t>(i)].type == FrameType::Stroke) return i;
  return end > 0 ? end - 1 : end;
}

bool GesturePrototype::isRest() const {
  if (frames.empty()) return false;
  for (const KeyFrame& f : frames)
    if (f.type != FrameType::Rest) return false;
  return true;
}

GesturePrototype parseGesture(std::string_view text, const std::string& file) {
  return Parser(text, file).run();
}

GesturePrototype loadGesture(const std::string& path) {
  return parseGesture(readFile(path, "gesture file"), path);
}

}  // namespace gesturelab::synth
