// Exporters: animation JSON (the docs/formats.md contract), BVH, MPEG-4 BAP. Each writes through
// writeFileAtomically (synth/file_io.h), so a failure leaves no partial output.
#pragma once

#include <nlohmann/json_fwd.hpp>
#include <string>

#include "synth/animation.h"
#include "synth/file_io.h"

namespace gesturelab::synth {

nlohmann::json animationToJson(const Animation& anim);
// Reads back what animationToJson wrote (frames, gestures, speech words, expressivity).
Animation animationFromJson(const nlohmann::json& j, const std::string& file = "");

void writeAnimationJson(const Animation& anim, const std::string& path);
Animation readAnimationJson(const std::string& path);

// BVH (Biovision hierarchy): HIERARCHY from the skeleton's rest offsets in centimetres, root
// channels Xposition Yposition Zposition Zrotation Xrotation Yrotation, others Z X Y rotations in
// degrees; MOTION at the animation's fps.
void writeBvh(const Animation& anim, const std::string& path);

// MPEG-4 Body Animation Parameters as a text .bap file (format version documented in the
// implementation): header, then per frame a mask line and a value line.
void writeBap(const Animation& anim, const std::string& path);

// By extension: .json, .bvh or .bap (SynthError otherwise).
void writeAnimation(const Animation& anim, const std::string& path);

}  // namespace gesturelab::synth
