// The stylised mannequin as data: one small mesh per body part, built procedurally (capsules and
// superellipsoids with smooth per-vertex normals) from the synth skeleton's rest offsets.
//
// Frames: a part's vertices are in the rest frame of the joint it is attached to — world axes
// (docs/design.md: metres, +x the agent's left, +y up, +z towards the viewer; every joint's rest
// orientation is the world frame, synth/skeleton.h) with the joint's rest position as origin. The
// renderer places a part with the joint's forward-kinematics world transform
// x_world = pos[joint] + world_rot[joint] * x_part. Triangles wind counter-clockwise seen from
// outside (outward normals).
#pragma once

#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "synth/skeleton.h"

namespace gesturelab::render {

// What a part is made of: selects its colour (lit palette, or the flat test palette of
// renderer.h). Hands have one material per side so that the flat test mode can find them.
enum class Material : std::uint8_t {
  Skin,      // head, neck, nose
  Shirt,     // torso, shoulders (trapezius)
  Sleeve,    // shoulder caps, upper arms, forearms
  Trousers,  // pelvis
  Hair,
  EyeWhite,
  Pupil,
  Mouth,
  HandRight,  // palm, thumb and fingers of the right hand (lit: skin)
  HandLeft,
  MarkerRight,  // wrist-joint markers (flat test mode only)
  MarkerLeft,
};
inline constexpr std::size_t kMaterialCount = 12;

// How a part follows the skeleton.
enum class Attachment : std::uint8_t {
  Joint,        // rigidly with `joint`
  Mouth,        // with `joint` (the head), scaled vertically about Mannequin::mouth_centre by
                // the mouth opening (see BodyRenderer::render)
  RightEye,     // with `joint` (the head), scaled vertically about Mannequin::eye_pivot[0] by
  LeftEye,      // the eyelid closure (AnimationFrame::blink), [1] for the left eye
  WristMarker,  // with `joint` (a wrist); drawn only in the flat test mode, over everything
};

// Linear blend skinning of one vertex between two joints: the posed position is
// (1 - weight_b) * T_a(x) + weight_b * T_b(x), T_k mapping rest-pose world coordinates to posed
// world coordinates for joint k (x -> pos[k] + world_rot[k] * (x - rest[k])).
struct SkinWeight {
  int joint_a = -1, joint_b = -1;
  float weight_b = 0.0f;  // 0 .. 1
};

struct PartMesh {
  std::string name;  // "head", "r_upper_arm", "l_index2", ...
  int joint = -1;    // index into synth::Skeleton::joints
  Attachment attachment = Attachment::Joint;
  Material material = Material::Skin;
  std::vector<glm::vec3> positions;    // metres, the joint's rest frame
  std::vector<glm::vec3> normals;      // unit, same frame, one per position
  std::vector<std::uint32_t> indices;  // triangles, into positions
  // Empty: every vertex follows `joint` rigidly. Otherwise one entry per position (the trunk,
  // which bends smoothly between pelvis, spine and chest).
  std::vector<SkinWeight> skin;
  std::size_t triangleCount() const { return indices.size() / 3; }
};

struct Mannequin {
  std::vector<PartMesh> parts;
  glm::vec3 mouth_centre{0.0f};  // head joint's rest frame, metres: the pivot of the mouth scale
  // Head joint's rest frame, metres: the pivots of the eyes' vertical scale ([0] right, [1]
  // left), on the lower lid line, so that a blink looks like the upper lid coming down.
  glm::vec3 eye_pivot[2]{};
  int head_joint = -1;
  std::size_t triangleCount() const;  // all parts, wrist markers included
};

// Builds the mannequin for `skeleton` (Skeleton::build's joint names; the proportions follow the
// rest offsets: trunk heights, shoulder width, arm and finger lengths). Parts: "trousers" (on the
// pelvis), "shirt" (one trunk skinned over pelvis, spine and chest), "neck", "head", "hair", and
// on the +z face "r_/l_eye" and "r_/l_pupil" (Attachment::RightEye / LeftEye), "r_/l_brow",
// "nose" and "mouth"; per side ("r_",
// "l_"): "shoulder" cap (on the clavicle), "upper_arm", "forearm", "wrist", "palm", the
// phalanges named after their joints ("r_thumb1".."r_pinky3": five fingers of three phalanges)
// and "wrist_marker". Throws RenderError when a joint it needs is missing.
Mannequin buildMannequin(const synth::Skeleton& skeleton);

}  // namespace gesturelab::render
