// MotorPlanner (§4, §5.3): times the concretized gestures of a GesturePlan (key-pose wrist
// targets in the spc-scaled McNeill space, elbow swivel, wrist orientation, hand shape; see
// synth/planning.h) with Fitts' law so that the stroke ends on the accent (docs/design.md
// "TMP timing", "Stroke sync").
#pragma once

#include <vector>

#include "synth/agent.h"
#include "synth/animation.h"
#include "synth/expressivity.h"
#include "synth/gesture_lang.h"
#include "synth/planning.h"

namespace gesturelab::synth {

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
