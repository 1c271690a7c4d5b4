// Idle motion (docs/design.md "Idle motion"): what keeps the body alive between and under the
// gestures — breathing, eye blinks and a short head nod on every pitch accent; between nods the
// head is still (the renderer keeps it in a cached layer then). It is seeded from the utterance
// (its words) and the synthesis seed only, never from the expressivity, so that every expressivity
// condition of one utterance shows the same idle motion (it is not what a study manipulates). Pure:
// from values to values.
//
// Frames (docs/design.md): joint local rotations in the rest axes (+x the agent's left, +y up, +z
// towards the viewer), radians. A positive rotation about +x tips the head forward (chin down: a
// nod); about +y turns the face towards the agent's left; about +z tilts the head top towards the
// agent's right.
#pragma once

#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "synth/skeleton.h"
#include "synth/speech.h"

namespace gesturelab::synth {

// Breathing: a raised-cosine cycle of kBreathPeriod seconds (±kBreathPeriodJitter, seeded, per
// utterance) with a seeded phase, shown as a shoulder rise of up to kBreathShoulderRise metres
// (both clavicles elevated, which the arms follow). The trunk joints (spine, chest) are left
// still: the renderer caches the trunk while it does not move (docs/design.md "Idle motion").
inline constexpr double kBreathPeriod = 4.0;          // s (0.25 Hz)
inline constexpr double kBreathPeriodJitter = 0.4;    // s
inline constexpr double kBreathShoulderRise = 0.004;  // m, at full inhalation

// Blinks: onsets kBlinkMinInterval .. kBlinkMaxInterval seconds apart (uniform, seeded), the
// first one kBlinkFirstMin .. kBlinkMaxInterval after t = 0; each lasts kBlinkDuration seconds:
// the lids close in kBlinkClose, stay shut for kBlinkShut and open in the rest (a real blink
// closes faster than it opens). With the shut plateau, every blink sampled at 25 fps has a frame
// within 5 ms of it, so it shows (nearly) shut lids.
inline constexpr double kBlinkMinInterval = 2.0;  // s
inline constexpr double kBlinkMaxInterval = 6.0;  // s
inline constexpr double kBlinkFirstMin = 0.5;     // s
inline constexpr double kBlinkDuration = 0.15;    // s
inline constexpr double kBlinkClose = 0.05;       // s
inline constexpr double kBlinkShut = 0.03;        // s

// Nods: on each word with a pitch accent (Animation::word_accents non-empty), a flexion of the
// head and neck that starts kNodLead seconds before the word's stressed vowel
// (SpokenWord::stress_time), peaks kNodRise later and is back kNodDuration after its start;
// amplitude kNodAmplitude × (0.8 .. 1.2, seeded per nod), shared kNodNeckShare by the neck and
// the rest by the head. Overlapping nods take the larger value (never more than one amplitude).
inline constexpr double kNodLead = 0.12;                               // s
inline constexpr double kNodRise = 0.16;                               // s
inline constexpr double kNodDuration = 0.40;                           // s
inline constexpr double kNodAmplitude = 4.0 * std::numbers::pi / 180;  // rad (4 degrees)
inline constexpr double kNodAmplitudeMax = 1.2 * kNodAmplitude;        // rad
inline constexpr double kNodNeckShare = 0.4;

struct Blink {
  double start = 0;  // s
  double duration = kBlinkDuration;
};

struct Nod {
  int word = -1;         // index into SpeechTiming::words
  double start = 0;      // s; peak at start + kNodRise, back at start + kNodDuration
  double amplitude = 0;  // rad
};

// Everything the idle motion of one utterance depends on, drawn once from the seed.
struct IdlePlan {
  double breath_period = kBreathPeriod;  // s
  double breath_phase = 0;               // rad, of the cycle at t = 0
  std::vector<Blink> blinks;             // in time order, onsets within [0, duration)
  std::vector<Nod> nods;                 // one per accented word that was spoken, in word order
};

// The idle motion at one instant.
struct IdlePose {
  double breath = 0;         // 0 exhaled .. 1 inhaled
  double shoulder_rise = 0;  // m, breath × kBreathShoulderRise
  double blink = 0;          // eyelid closure, 0 open .. 1 closed
  double nod = 0;            // rad, total head + neck flexion (>= 0)
};

// The seed the idle motion uses: `seed` mixed with the words' text, so that two utterances with
// the same synthesis seed still differ, and the expressivity plays no part.
std::uint64_t idleSeed(const SpeechTiming& speech, std::uint64_t seed);

// Plans the idle motion of an utterance lasting `duration` seconds. `word_accents` has one entry
// per speech word ("" when the word carries no pitch accent); a word that produced no speech
// (start == end) gets no nod. Throws SynthError when the sizes differ or duration is not finite
// and >= 0.
IdlePlan planIdle(const SpeechTiming& speech, const std::vector<std::string>& word_accents,
                  double duration, std::uint64_t seed);

// The idle motion at time t (seconds).
IdlePose idleAt(const IdlePlan& plan, double t);

// Eyelid closure of one blink at time `since` seconds after its start: 0 outside
// [0, duration], 1 while shut; smooth (sin²) closing and opening ramps.
double blinkClosure(double since, double duration);

// Head + neck flexion of one nod of amplitude 1 at `since` seconds after its start: 0 outside
// [0, kNodDuration], peak 1 at kNodRise, C1-smooth (sin² up, cos² down).
double nodShape(double since);

// Sets the local rotations the idle motion drives — neck and head (the nod) and both
// clavicles (the breathing's shoulder rise) — in `pose`; every other joint is left as it is.
// Throws SynthError when the skeleton lacks one of those joints.
void applyIdle(const Skeleton& skeleton, const IdlePose& idle, Pose& pose);

}  // namespace gesturelab::synth
