// The screen-space visibility of a manipulation (`gesturelab compare`): how far apart, in pixels
// of a width x height image under the renderer's camera (synth/camera.h), the hands of two
// animations of the same utterance are, over the frames where either moves (docs/design.md
// "Visibility", docs/formats.md "Comparison output"). Pure and deterministic; no GL.
#pragma once

#include <array>
#include <glm/vec2.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "synth/animation.h"

namespace gesturelab::synth {

// The hand points compared, per hand: the wrist and the end sites of the five distal phalanges.
inline constexpr std::size_t kComparedPointsPerHand = 6;
inline constexpr std::size_t kComparedPoints = 2 * kComparedPointsPerHand;  // 12

// The defaults and why: docs/design.md "Visibility".
struct CompareOptions {
  int width = 640, height = 480;  // px, the image the distances are measured in (positive)
  // m: a frame counts when a wrist of either animation is more than this far from that
  // animation's own first-frame position of that wrist (its rest); finite, >= 0.
  double rest_threshold = 0.05;
  // What the errors call the two animations (e.g. their file names).
  std::string label_a = "A", label_b = "B";
};

struct FeatureDelta {
  std::string name;  // featureList's name, e.g. "mean_wrist_distance_m"
  double a = 0, b = 0;
  double delta = 0;  // b - a
};

// Pixel distances are Euclidean distances between the projected points of A and B in the same
// frame. Every mean over frames is over the frames compared; all are 0 when none is.
struct ScreenDifference {
  int width = 0, height = 0;  // px (the options')
  double rest_threshold = 0;  // m (the options')
  int frames_total = 0;       // frames of each animation
  int frames_compared = 0;    // frames where a wrist of A or of B is away from its rest
  double mean_px = 0;         // mean over frames of the mean over the 12 points
  double wrist_px = 0;        // mean over frames of the mean over the 2 wrists
  double p95_px = 0;          // 95th percentile (nearest rank) of the per-frame 12-point mean
  double max_px = 0;          // maximum of the per-frame 12-point mean
  double hand_px[2]{0, 0};    // [0] right, [1] left: mean over frames of the hand's 6 points
  double closure_diff = 0;    // mean over frames and both hands of |hand_closure B - A|
  std::vector<FeatureDelta> features;  // computeFeatures of A and B, featureList order
};

// Throws SynthError (naming the labels) when the frame rates or frame counts differ, either
// animation has no frames, a skeleton lacks a wrist or a distal phalanx (r_/l_ wrist,
// thumb3, index3, middle3, ring3, pinky3), a frame's rotations do not match its skeleton, or
// the options are out of range.
ScreenDifference compareAnimations(const Animation& a, const Animation& b,
                                   const CompareOptions& options = {});

// The 12 hand points of every frame of `anim` in pixels of a width x height image under the
// renderer's camera, exactly the points compareAnimations measures: [frame][hand * 6 + point],
// hand 0 right ("r_"), 1 left ("l_"); point 0 the wrist, 1..5 the end sites of the thumb, index,
// middle, ring and pinky distal phalanges; pixels x right, y down (synth/camera.h). What a camera
// shows of the hands, e.g. for a computational observer. Throws SynthError as compareAnimations
// does (no frames, a missing joint, a frame that does not match its skeleton, a bad size).
std::vector<std::array<glm::dvec2, kComparedPoints>> projectHandPoints(const Animation& anim,
                                                                       int width, int height);

// The motion features (featureList names) that check a dimension (README "Manipulation check"):
// oac gesture_count; spc mean_wrist_distance_m, elbow_lateral_offset_m; tmp
// mean_stroke_duration_s; flt retractions, mean_jerk_mps3; pwr peak_acceleration_mps2,
// mean_hand_closure, overshoot_m; rep stroke_count. Throws SynthError for an unknown dimension.
std::vector<std::string> dimensionFeatures(std::string_view dimension);

}  // namespace gesturelab::synth
