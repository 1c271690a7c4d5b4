// GesturePlanner (§4, §5.3): the Overall Activation filter, prototype matching, power's fist
// blend, stroke expansion for Repetition, and rest-phase scheduling with the Fluidity threshold.
#pragma once

#include <array>
#include <vector>

#include "synth/agent.h"
#include "synth/apml.h"
#include "synth/expressivity.h"
#include "synth/lexicon.h"
#include "synth/motor_planner.h"
#include "synth/speech.h"

namespace gesturelab::synth {

// One repeated stroke (stroke expansion, §5.3): its stroke end and amplitude (1 = the whole
// stroke; less for a beat superimposed on the hold, see repeatTiming).
struct Repetition {
  double t = 0;  // seconds, on a stressed syllable
  double amplitude = 1.0;
};

struct PlannedGesture {
  const GesturePrototype* prototype = nullptr;
  int tag = -1;             // index into Apml::tags
  int affiliate_word = -1;  // index into speech words
  double intensity = 0.5;
  double stroke_end = 0;                    // seconds: onset of the affiliate's stressed vowel
  std::vector<Repetition> repetitions;      // later strokes (stroke expansion), in time order
  std::array<bool, 2> uses{false, false};   // [0] right, [1] left
  std::array<bool, 2> retract{true, true};  // per hand: retract to rest after this gesture
  std::array<GestureKeys, 2> keys;          // concretized per hand (empty if unused)
  double stroke_duration = 0;               // seconds (Fitts, with this setting's tmp and spc)
  double nominal_stroke_duration = 0;       // seconds, with spc = tmp = 0 (used for selection)
};

// Planning constants shared by the GesturePlanner and the MotorPlanner.
inline constexpr double kMinHold = 0.08;         // s: a stroke end is held at least this long
inline constexpr double kMinPreparation = 0.12;  // s: the shortest preparation we accept

struct GesturePlan {
  std::vector<PlannedGesture> gestures;  // in time order
  double retract_threshold = 0;          // seconds, the fluidity threshold used
  double horizon = 0;                    // seconds, the repetition horizon used
};

// Beats (the lexicon's `beat` prototype) carry rhythm only; within a repetition horizon they are
// superimposed on the gesture before them as a repetition of its stroke (§5.1, §5.3).
bool isBeat(const GesturePrototype& proto);

// docs/design.md OAC filter: a tag is matched iff oac > 0 and intensity <= oac.
bool passesActivation(const ApmlTag& tag, double oac);

// §5.3 Fluidity: minimum pause (seconds) for retracting to rest; rises linearly with flt.
double retractThreshold(const AgentProfile& agent, double flt);
// §5.3 Repetition: lookahead horizon h0 (1 + rep) seconds; rep = -1 never repeats.
double repetitionHorizon(const AgentProfile& agent, double rep);

GesturePlan planGestures(const Apml& apml, const SpeechTiming& speech, const Lexicon& lexicon,
                         const AgentProfile& agent, const Expressivity& expr);

}  // namespace gesturelab::synth
