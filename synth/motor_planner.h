// MotorPlanner (§4, §5.3): concretizes abstract gestures — key-pose wrist targets in the
// spc-scaled McNeill space, elbow swivel, wrist orientation, hand shape — and times them with
// Fitts' law so that the stroke ends on the accent (docs/design.md "TMP timing", "Stroke sync").
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>
#include <vector>

#include "synth/agent.h"
#include "synth/animation.h"
#include "synth/expressivity.h"
#include "synth/gesture_lang.h"
#include "synth/skeleton.h"

namespace gesturelab::synth {

struct GesturePlan;

// One hand's key pose, concrete.
struct KeyPose {
  FrameType type = FrameType::Stroke;
  glm::dvec3 target{0.0};              // wrist target, world, metres (after spc scaling)
  double swivel = 0;                   // radians (after the spc swivel formula)
  glm::dquat orientation{1, 0, 0, 0};  // hand world orientation (rest frame -> world)
  FingerCurl curl{};                   // after the power fist blend
  bool noise = false;                  // ADDNOISE
};

// A prototype concretized for one hand: one KeyPose per prototype frame.
struct GestureKeys {
  std::vector<KeyPose> frames;
  int stroke_begin = 0, stroke_end = 0;  // indices into frames
};

// `rest` selects the unscaled rest-pose behaviour (no spc, no power).
GestureKeys concretize(const GesturePrototype& proto, Side side, const AgentProfile& agent,
                       const Expressivity& expr, bool rest = false);

// §5.3 Temporal Extent (docs/design.md): T = a + b log2(d_cm + 1) with d in centimetres and
// b = (1 - tmp_gain * tmp) * b0, so that positive tmp is faster.
double fittsB(const AgentProfile& agent, double tmp);
double fittsTime(const AgentProfile& agent, double b, double distance_m);

// Durations of the phases of a concretized gesture, seconds.
// Stroke: sum over the stroke's key segments with b * stroke_speedup (only the stroke is sped
// up by the stroke accent). Preparation: from `from` to the first frame, then the pre-stroke
// frames, with plain b.
double strokeDuration(const GestureKeys& g, const AgentProfile& agent, const Expressivity& expr);
double preparationDuration(const GestureKeys& g, const glm::dvec3& from, const AgentProfile& agent,
                           const Expressivity& expr);

// Stroke expansion (§5.3 Repetition): the timing of a repeated stroke of amplitude f in (0, 1].
// f = 1 repeats the whole stroke through all its keys; f < 1 returns only the fraction f of the
// way from the stroke end towards the stroke start (along the chord) and strikes again from
// there: a beat superimposed on the hold (§5.1), whose return is timed like its stroke.
struct RepeatTiming {
  double stroke = 0;  // s, the repeated stroke (with the stroke speed-up)
  double back = 0;    // s, the return towards the stroke start before it
};
RepeatTiming repeatTiming(const GestureKeys& g, double amplitude, const AgentProfile& agent,
                          const Expressivity& expr);

// A timed key on one hand's track.
struct TimedKey {
  double t = 0;  // seconds
  KeyPose pose;
  bool noisy_segment = false;  // ADDNOISE applies from this key to the next
};

struct MotorPlan {
  std::vector<TimedKey> track[2];  // [0] right, [1] left; strictly increasing t
  std::vector<AnimatedGesture> gestures;
};

// Times every key of the scheduled gestures on each hand's track, from t = 0 (at rest) to
// `duration`.
MotorPlan buildMotorPlan(const GesturePlan& plan, const GesturePrototype& rest,
                         const AgentProfile& agent, const Expressivity& expr, double duration);

}  // namespace gesturelab::synth
