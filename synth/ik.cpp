// Analytic two-bone arm IK (Tolani, Goswami & Badler 2000, "Real-time inverse kinematics
// techniques for anthropomorphic limbs", Graphical Models 62(5), 2000: the elbow flexion follows
// from the shoulder–wrist distance alone, and the remaining degree of freedom is the swivel
// angle of the elbow on a circle around the shoulder–wrist axis).
//
// All positions are world coordinates in metres (docs/design.md: +x the agent's left, +y up, +z
// towards the viewer); angles are radians.
//
// Swivel circle basis (our convention, documented in ik.h):
//   n = unit shoulder->wrist axis,
//   u = the world "down" direction (0,-1,0) projected onto the plane perpendicular to n and
//       normalised: swivel 0 puts the elbow at the lowest point of the circle. When the axis is
//       vertical (|projection| < 1e-9) there is no lowest point; we then use the world
//       "backwards" direction (0,0,-1) projected the same way (the elbow behind the arm, as when
//       the hand is held right below or above the shoulder).
//   v = side * (n x u), negated if needed so that v . (side,0,0) >= 0: positive swivel turns the
//       elbow outwards, away from the body midline. (v . x = 0 only for a horizontal axis in
//       the shoulder's frontal plane; there side * (n x u) is kept.)
//   elbow(swivel) = centre + r (cos(swivel) u + sin(swivel) v).
#include "synth/ik.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "synth/error.h"

namespace gesturelab::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct SwivelBasis {
  glm::dvec3 n, u, v;
};

// n must be a unit vector.
SwivelBasis swivelBasis(const glm::dvec3& n, double side) {
  SwivelBasis b;
  b.n = n;
  const glm::dvec3 down(0.0, -1.0, 0.0);
  glm::dvec3 u = down - glm::dot(down, n) * n;
  if (glm::length(u) < 1e-9) {
    const glm::dvec3 back(0.0, 0.0, -1.0);
    u = back - glm::dot(back, n) * n;
  }
  b.u = glm::normalize(u);
  glm::dvec3 v = side * glm::cross(n, b.u);
  if (glm::dot(v, glm::dvec3(side, 0.0, 0.0)) < 0.0) v = -v;
  b.v = v;
  return b;
}

void validateChain(const ArmChain& chain) {
  if (!(chain.upper > 0.0) || !(chain.lower > 0.0) || !std::isfinite(chain.upper) ||
      !std::isfinite(chain.lower)) {
    throw SynthError("arm IK: bone lengths must be positive");
  }
  if (chain.side != 1.0 && chain.side != -1.0) {
    throw SynthError("arm IK: side must be +1 (left) or -1 (right)");
  }
  if (!(chain.max_elbow_flexion > 0.0) || chain.max_elbow_flexion > kPi) {
    throw SynthError("arm IK: max_elbow_flexion must be in (0, pi]");
  }
}

}  // namespace

ArmSolution solveArmIK(const ArmChain& chain, const glm::dvec3& target, double swivel) {
  validateChain(chain);
  const double a = chain.upper, b = chain.lower;
  const glm::dvec3 d = target - chain.shoulder;
  const double dist = glm::length(d);
  // Direction of the shoulder->wrist axis; a target on the shoulder itself has none, so the arm
  // then points straight down.
  const glm::dvec3 n = dist > 1e-12 ? d / dist : glm::dvec3(0.0, -1.0, 0.0);

  ArmSolution sol;
  if (dist >= a + b) {
    // Too far (or exactly at full reach): straight arm pointing at the target.
    sol.elbow = chain.shoulder + a * n;
    sol.wrist = chain.shoulder + (a + b) * n;
    sol.elbow_flexion = 0.0;
    sol.reached = glm::length(sol.wrist - target) <= 1e-9;
    return sol;
  }

  // Law of cosines: dist^2 = a^2 + b^2 + 2ab cos(flexion), flexion 0 = straight.
  double cos_flex = (dist * dist - a * a - b * b) / (2.0 * a * b);
  cos_flex = std::clamp(cos_flex, -1.0, 1.0);
  double flexion = std::acos(cos_flex);
  double reach = dist;
  bool too_near = false;
  if (flexion > chain.max_elbow_flexion) {
    // Too near: the elbow stops at its limit and the wrist stays on the shoulder–target line.
    flexion = chain.max_elbow_flexion;
    reach = std::sqrt(std::max(0.0, a * a + b * b + 2.0 * a * b * std::cos(flexion)));
    too_near = true;
  }

  // Angle at the shoulder between the axis and the upper arm.
  double cos_sh = reach > 1e-12 ? (a * a + reach * reach - b * b) / (2.0 * a * reach) : 1.0;
  cos_sh = std::clamp(cos_sh, -1.0, 1.0);
  const double sin_sh = std::sqrt(std::max(0.0, 1.0 - cos_sh * cos_sh));

  const SwivelBasis basis = swivelBasis(n, chain.side);
  const glm::dvec3 centre = chain.shoulder + a * cos_sh * n;
  const double radius = a * sin_sh;
  sol.elbow = centre + radius * (std::cos(swivel) * basis.u + std::sin(swivel) * basis.v);
  sol.wrist = chain.shoulder + reach * n;
  sol.elbow_flexion = flexion;
  sol.reached = !too_near && glm::length(sol.wrist - target) <= 1e-9;
  return sol;
}

double swivelAngle(const ArmChain& chain, const glm::dvec3& elbow, const glm::dvec3& wrist) {
  const glm::dvec3 d = wrist - chain.shoulder;
  const double dist = glm::length(d);
  const glm::dvec3 n = dist > 1e-12 ? d / dist : glm::dvec3(0.0, -1.0, 0.0);
  const SwivelBasis basis = swivelBasis(n, chain.side);
  const glm::dvec3 e = elbow - chain.shoulder;
  const glm::dvec3 p = e - glm::dot(e, n) * n;  // elbow offset from the circle's axis
  if (glm::length(p) < 1e-12) return 0.0;       // straight arm: every swivel is the same
  return std::atan2(glm::dot(p, basis.v), glm::dot(p, basis.u));
}

// §5.3 Spatial Extent, elbow swivel (docs/design.md "Elbow swivel": exactly the paper's formula,
// theta measured from the elbow hanging straight down).
double spcSwivel(double theta, double spc) {
  if (!std::isfinite(spc) || spc < -1.0 || spc > 1.0) {
    throw SynthError("spc " + std::to_string(spc) + " is outside [-1, 1]");
  }
  const double scaled = theta * (1.0 + 0.5 * spc);
  return spc >= 0.0 ? std::min(scaled, kPi / 2.0) : std::max(scaled, 0.0);
}

}  // namespace gesturelab::synth
