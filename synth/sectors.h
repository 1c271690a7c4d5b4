// McNeill's gesture space (McNeill 1992, the paper's Fig. 4): sector centres relative to the
// solar plexus, and the §5.3 Spatial Extent scaling of them.
#pragma once

#include <glm/vec3.hpp>

#include "synth/agent.h"
#include "synth/gesture_lang.h"
#include "synth/skeleton.h"

namespace gesturelab::synth {

// Centre of a sector in the hand's own frame relative to the solar plexus, metres:
// x towards the hand's own side, y up, z forwards (towards the listener).
glm::dvec3 sectorCentre(SectorX x, SectorY y, SectorZ z);

// §5.3 Spatial Extent (docs/design.md: the diagonal form of the paper's homogeneous matrix):
// p' = (p.x (1 + spc h), p.y (1 + spc v), p.z (1 + spc f)) about the solar plexus, where h, v, f
// are the agent's spc_horiz/vert/front factors; axes marked :fixed are not scaled. Explicit
// POSITION points are scaled likewise unless `scale_explicit` is false (rest poses).
glm::dvec3 armTargetRelative(const ArmSpec& arm, const AgentProfile& agent, double spc,
                             bool scale_explicit = true);

// The solar plexus in world coordinates (docs/design.md world frame).
glm::dvec3 solarPlexus(const BodyDimensions& body);

// Hand-relative point (x towards the hand's side) to world coordinates.
glm::dvec3 handToWorld(const glm::dvec3& rel, Side side, const BodyDimensions& body);

// A direction token for one hand as a world unit vector (see gesture_lang.h Direction).
glm::dvec3 directionVector(Direction d, Side side);

}  // namespace gesturelab::synth
