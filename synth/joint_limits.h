// What the body can do (docs/design.md "Joint limits", "Reach", "Clavicle", "Torso volume"):
// range-of-motion limits of the wrist and the shoulder, the soft reach limit applied to wrist
// targets, the clavicle's share in raising the arm, and the volume of the trunk the hands must
// stay out of.
//
// Frames: world (docs/design.md: metres, +x the agent's left, +y up, +z towards the viewer). The
// trunk does not rotate in any animation the synthesis makes, so "relative to the trunk" is the
// world frame here. Angles are radians.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include "synth/agent.h"
#include "synth/ik.h"
#include "synth/skeleton.h"

namespace gesturelab::synth {

// ---- Wrist (docs/design.md "Joint limits") ----------------------------------------------------
// The wrist joint's local rotation R (forearm frame -> hand frame, skeleton.h) carries the
// forearm's pronation/supination as well as the wrist's own two axes. It is read in the skeleton's
// ZXY Euler order, R = Rz(z) Rx(x) Ry(y), which in the forearm frame (y along the forearm towards
// the elbow, z the elbow's bend side, which is the thumb side at rest) is:
//   flexion   = s z   (towards the palm; s = +1 right hand, -1 left: the palms face the midline)
//   deviation = x     (positive: ulnar, the fingers towards the little finger; negative: radial)
//   pronation = s y   (positive: pronation, the palm turning backwards/down from the thumb-forward
//                      neutral; negative: supination)
struct WristAngles {
  double flexion = 0, deviation = 0, pronation = 0;
};
WristAngles wristAngles(Side side, const glm::dmat3& wrist_local);
glm::dmat3 wristRotation(Side side, const WristAngles& a);

// The wrist's range of motion, radians (table and sources in docs/design.md "Joint limits").
struct WristRange {
  double flexion_max, extension_max;  // flexion in [-extension_max, flexion_max]
  double ulnar_max, radial_max;       // deviation in [-radial_max, ulnar_max]
  double pronation_max, supination_max;
};
WristRange wristRange();

// The local rotation with each angle clamped to its range (identity inside the range).
glm::dmat3 clampWrist(Side side, const glm::dmat3& wrist_local);

// ---- Shoulder ---------------------------------------------------------------------------------
// The glenohumeral joint as the direction of the upper arm, u = unit shoulder->elbow (world):
//   elevation = the angle between u and straight down (0 = hanging, pi/2 = horizontal);
//   extension = asin(-u.z): how far the elbow points behind the frontal plane of the shoulder;
//   adduction = asin(-side u.x), side = +1 left, -1 right: how far it points across the sagittal
//               plane of the shoulder, towards the other side of the body.
struct ShoulderAngles {
  double elevation = 0, extension = 0, adduction = 0;
};
ShoulderAngles shoulderAngles(double side, const glm::dvec3& upper_dir);

struct ShoulderRange {
  double elevation_max, extension_max, adduction_max;
};
ShoulderRange shoulderRange();

// How far the angles lie outside the range (radians, the largest excess; 0 inside).
double shoulderExcess(const ShoulderAngles& a);

// The swivel (radians, ik.h convention) nearest to `swivel` whose elbow keeps the shoulder inside
// its range for the wrist at `target`; `swivel` itself when it already does. Searched on the
// swivel circle in 1-degree steps in both directions; where no swivel is inside the range, the
// one with the smallest excess.
double limitSwivel(const ArmChain& chain, const glm::dvec3& target, double swivel);

// ---- Reach (docs/design.md "Reach") -----------------------------------------------------------
// The soft reach limit of a wrist target, measured from the shoulder along the shoulder->target
// line: distances up to the knee k = kReachKnee L are kept, beyond it they are compressed towards
// the limit r = kReachLimit L (L = upper arm + forearm) as d' = k + (r - k) e / (e + r - k),
// e = d - k: continuous with slope 1 at the knee, strictly increasing (a farther target stays
// farther), never reaching r. So no target locks the arm straight, and Spatial Extent keeps
// acting near the edge of the reach.
// The same function with knee and limit kFrameReachKnee and kFrameReachLimit guards the wrist on
// every frame: the spline between keys may swing past them (into a hold or the rest pose), and
// there the arm bends a little less instead of locking straight. The rest pose (0.987 L for the
// default body) lies below this knee and is left as it is.
inline constexpr double kReachKnee = 0.80;
inline constexpr double kReachLimit = 0.95;
inline constexpr double kFrameReachKnee = 0.99;
inline constexpr double kFrameReachLimit = 0.999;
double softReachDistance(double distance, double arm_length, double knee = kReachKnee,
                         double limit = kReachLimit);
glm::dvec3 limitReach(const glm::dvec3& shoulder, const glm::dvec3& target, double arm_length,
                      double knee = kReachKnee, double limit = kReachLimit);

// ---- Clavicle (docs/design.md "Clavicle") -----------------------------------------------------
// The clavicle's elevation for a wrist target `height` metres above the (rest) shoulder joint:
// 0 at or below the shoulder, rising smoothly (smoothstep) to kClavicleMax at kClavicleFullHeight
// above it and staying there. The sternoclavicular joint raises the shoulder with it.
inline constexpr double kClavicleMax = 0.26;         // radians, 15 degrees
inline constexpr double kClavicleFullHeight = 0.30;  // metres
double clavicleElevation(double height);
// The clavicle's local rotation for an elevation (radians): about the world z axis, lifting the
// clavicle's lateral end (so Rz(-elevation) for the right side, Rz(elevation) for the left).
glm::dmat3 clavicleRotation(Side side, double elevation);

// ---- Torso volume (docs/design.md "Torso volume") ---------------------------------------------
// The trunk as a superelliptic cylinder from the hip joint to the shoulder joints' height,
// |x / a|^p + |(z - zc) / b|^p <= 1 with p = 2 / 0.78: the renderer's shirt (render/mesh.cpp)
// at its widest, scaled with the shoulder half width like it.
struct TorsoVolume {
  double bottom = 0, top = 0;  // world heights, metres
  double half_width = 0, half_depth = 0, centre_z = 0;
  double exponent = 2.0 / 0.78;
  // True when `p` (world) lies within `margin` metres of the volume (inside it grown by margin).
  bool contains(const glm::dvec3& p, double margin = 0.0) const;
};
TorsoVolume torsoVolume(const BodyDimensions& body);

}  // namespace gesturelab::synth
