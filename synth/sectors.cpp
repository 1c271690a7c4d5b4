#include "synth/sectors.h"

namespace gesturelab::synth {
namespace {

// The one data table of sector centres (metres, hand frame, relative to the solar plexus).
// Lateral: XCC on the midline, XC in front of the same-side half of the chest, XP beside the
// body, XEP at the extreme periphery, XOppC across the midline. Vertical: from YLowerEP (below
// the hips) to YUpperEP (above the head). Frontal: distance in front of the solar plexus.
constexpr double kX[] = {/*EP*/ 0.52, /*P*/ 0.34, /*C*/ 0.14, /*CC*/ 0.0, /*OppC*/ -0.14};
constexpr double kY[] = {/*UpperEP*/ 0.44, /*UpperP*/ 0.30,  /*UpperC*/ 0.16,
                         /*CC*/ 0.0,
                         /*LowerC*/ -0.10, /*LowerP*/ -0.22, /*LowerEP*/ -0.34};
constexpr double kZ[] = {/*Near*/ 0.10, /*Middle*/ 0.18, /*Far*/ 0.28};

}  // namespace

glm::dvec3 sectorCentre(SectorX x, SectorY y, SectorZ z) {
  return {kX[static_cast<int>(x)], kY[static_cast<int>(y)], kZ[static_cast<int>(z)]};
}

glm::dvec3 armTargetRelative(const ArmSpec& arm, const AgentProfile& agent, double spc,
                             bool scale_explicit) {
  const bool explicit_point = arm.position.has_value();
  glm::dvec3 p = explicit_point ? *arm.position : sectorCentre(arm.x, arm.y, arm.z);
  if (explicit_point && !scale_explicit) return p;
  // §5.3: p'_i = diag(1 + spc * spc_agent) p_i, relative to the solar plexus.
  if (!arm.x_fixed) p.x *= 1.0 + spc * agent.spc_horiz;
  if (!arm.y_fixed) p.y *= 1.0 + spc * agent.spc_vert;
  if (!arm.z_fixed) p.z *= 1.0 + spc * agent.spc_front;
  return p;
}

glm::dvec3 solarPlexus(const BodyDimensions& body) {
  return {0.0, body.solar_plexus_height, body.solar_plexus_front};
}

glm::dvec3 handToWorld(const glm::dvec3& rel, Side side, const BodyDimensions& body) {
  const double outwards = side == Side::Right ? -1.0 : 1.0;  // +x is the agent's left
  return solarPlexus(body) + glm::dvec3(outwards * rel.x, rel.y, rel.z);
}

glm::dvec3 directionVector(Direction d, Side side) {
  const double outwards = side == Side::Right ? -1.0 : 1.0;
  switch (d) {
    case Direction::Up:
      return {0, 1, 0};
    case Direction::Down:
      return {0, -1, 0};
    case Direction::Inwards:
      return {-outwards, 0, 0};
    case Direction::Outwards:
      return {outwards, 0, 0};
    case Direction::Away:
      return {0, 0, 1};
    case Direction::Towards:
      return {0, 0, -1};
  }
  return {0, 0, 1};
}

}  // namespace gesturelab::synth
