// The agent's joint hierarchy (BVH-friendly names, MPEG-4 BAP mapping) and forward kinematics.
// World frame (docs/design.md): metres, origin on the floor between the feet, +x the agent's left,
// +y up, +z towards the viewer. Rest pose: standing, arms hanging, palms facing the thighs.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "synth/agent.h"
#include "synth/gesture_lang.h"

namespace gesturelab::synth {

struct Joint {
  std::string name;  // "pelvis", "spine", "chest", "neck", "head", "r_clavicle", "r_shoulder",
                     // "r_elbow", "r_wrist", "r_index1".."r_index3", ... (l_ likewise)
  int parent = -1;   // index into Skeleton::joints; -1 for the root
  glm::dvec3 offset{0.0};    // rest-pose offset from the parent joint, metres, world axes
  glm::dvec3 end_site{0.0};  // for leaves: offset of the end site (head top, fingertip)
  std::string bap;           // MPEG-4 BAP joint name this joint maps to (e.g. "r_shoulder"), or ""
};

struct Skeleton {
  std::vector<Joint> joints;                // parents before children
  int find(const std::string& name) const;  // -1 if absent
  static Skeleton build(const BodyDimensions& body);
};

// A pose: a local rotation per joint (rotation relative to the parent, applied to the rest
// offsets) and the root position.
struct Pose {
  glm::dvec3 root{0.0};
  std::vector<glm::dmat3> local;  // one per joint
};
Pose restPose(const Skeleton& skel);

// World positions of every joint (and world orientations if `world_rot` is given).
std::vector<glm::dvec3> forwardKinematics(const Skeleton& skel, const Pose& pose,
                                          std::vector<glm::dmat3>* world_rot = nullptr);

// Euler angles, radians, in BVH channel order "Zrotation Xrotation Yrotation":
// R = Rz(e.z) * Rx(e.x) * Ry(e.y). The JSON "joints" entries use the same convention.
glm::dmat3 eulerZXYToMatrix(const glm::dvec3& e);
glm::dvec3 matrixToEulerZXY(const glm::dmat3& m);

enum class Side { Right, Left };

// Sets the shoulder/elbow/wrist local rotations of one arm so that forward kinematics puts the
// elbow and wrist at the given world positions (which must be consistent with the arm's bone
// lengths, measured from the shoulder joint where the pose's trunk and clavicle rotations put
// it) and the hand at world orientation `hand_world` (columns: the hand's rest-frame axes
// expressed in world coordinates). The clavicle's local rotation is left as `pose` has it.
void setArmPose(const Skeleton& skel, Pose& pose, Side side, const glm::dvec3& elbow,
                const glm::dvec3& wrist, const glm::dmat3& hand_world);

// Bends the finger joints of one hand: curl 0 = straight .. 1 = fully flexed.
void setHandCurl(const Skeleton& skel, Pose& pose, Side side, const FingerCurl& curl);

// World orientation of a hand (rest-frame axes in world coordinates) whose fingers point along
// `finger_dir` and whose palm faces `palm_normal` (both world, not necessarily orthogonal).
glm::dmat3 handOrientation(Side side, const glm::dvec3& finger_dir, const glm::dvec3& palm_normal);

// Outward normal of the palm in the rest pose (world axes): +x for the right hand (it faces the
// right thigh, i.e. the midline), -x for the left. The rest finger direction is (0,-1,0).
glm::dvec3 restPalmNormal(Side side);

// Rest-pose flexion axis (unit, world axes of the rest pose = the joint's local frame) of a
// finger or thumb joint: rotating the phalanx by a positive angle about it curls it towards the
// palm. It is bone direction x palm normal. Throws SynthError for a joint that is not a finger.
glm::dvec3 fingerFlexionAxis(const Skeleton& skel, int joint);

}  // namespace gesturelab::synth
