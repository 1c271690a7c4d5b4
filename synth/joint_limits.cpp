// Joint ranges, the soft reach limit, the clavicle's share and the torso volume (joint_limits.h;
// every number is explained in docs/design.md under the heading its section names).
#include "synth/joint_limits.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

#include "synth/error.h"

namespace gesturelab::synth {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// docs/design.md "Joint limits": the wrist and forearm as the American Academy of Orthopaedic
// Surgeons' average ranges of motion (AAOS 1965, "Joint Motion: Method of Measuring and
// Recording"): flexion 80, extension 70, ulnar deviation 30, radial deviation 20, pronation 80,
// supination 80 degrees.
constexpr WristRange kWrist = {80 * kDeg, 70 * kDeg, 30 * kDeg, 20 * kDeg, 80 * kDeg, 80 * kDeg};

// docs/design.md "Joint limits": the shoulder, tighter than the AAOS norms (flexion/abduction
// 180, extension 60, horizontal adduction 45 past straight forward) where the mannequin's
// simple shoulder would look broken before the real one stops: elevation 170, extension behind
// the frontal plane 50, adduction across the sagittal plane 45 degrees.
constexpr ShoulderRange kShoulder = {170 * kDeg, 50 * kDeg, 45 * kDeg};

double sideSign(Side side) { return side == Side::Right ? 1.0 : -1.0; }

}  // namespace

WristAngles wristAngles(Side side, const glm::dmat3& wrist_local) {
  const glm::dvec3 e = matrixToEulerZXY(wrist_local);  // R = Rz(e.z) Rx(e.x) Ry(e.y)
  const double s = sideSign(side);
  return {s * e.z, e.x, s * e.y};
}

glm::dmat3 wristRotation(Side side, const WristAngles& a) {
  const double s = sideSign(side);
  return eulerZXYToMatrix({a.deviation, s * a.pronation, s * a.flexion});
}

WristRange wristRange() { return kWrist; }

glm::dmat3 clampWrist(Side side, const glm::dmat3& wrist_local) {
  WristAngles a = wristAngles(side, wrist_local);
  const WristAngles in = a;
  a.flexion = std::clamp(a.flexion, -kWrist.extension_max, kWrist.flexion_max);
  a.deviation = std::clamp(a.deviation, -kWrist.radial_max, kWrist.ulnar_max);
  a.pronation = std::clamp(a.pronation, -kWrist.supination_max, kWrist.pronation_max);
  if (a.flexion == in.flexion && a.deviation == in.deviation && a.pronation == in.pronation)
    return wrist_local;
  return wristRotation(side, a);
}

ShoulderAngles shoulderAngles(double side, const glm::dvec3& upper_dir) {
  const double len = glm::length(upper_dir);
  if (!(len > 1e-12)) throw SynthError("shoulderAngles: zero upper-arm direction");
  const glm::dvec3 u = upper_dir / len;
  ShoulderAngles a;
  a.elevation = std::acos(std::clamp(-u.y, -1.0, 1.0));
  a.extension = std::asin(std::clamp(-u.z, -1.0, 1.0));
  a.adduction = std::asin(std::clamp(-side * u.x, -1.0, 1.0));
  return a;
}

ShoulderRange shoulderRange() { return kShoulder; }

double shoulderExcess(const ShoulderAngles& a) {
  return std::max({0.0, a.elevation - kShoulder.elevation_max,
                   a.extension - kShoulder.extension_max, a.adduction - kShoulder.adduction_max});
}

double limitSwivel(const ArmChain& chain, const glm::dvec3& target, double swivel) {
  const auto excess = [&](double sw) {
    const ArmSolution s = solveArmIK(chain, target, sw);
    return shoulderExcess(shoulderAngles(chain.side, s.elbow - chain.shoulder));
  };
  double best = swivel, best_excess = excess(swivel);
  if (best_excess == 0.0) return swivel;
  // Nearest first: +1, -1, +2, -2, ... degrees away from the requested swivel.
  for (int k = 1; k <= 180; ++k) {
    for (double sign : {1.0, -1.0}) {
      const double sw = swivel + sign * k * kDeg;
      const double e = excess(sw);
      if (e == 0.0) return sw;
      if (e < best_excess) best = sw, best_excess = e;
    }
  }
  return best;
}

double softReachDistance(double distance, double arm_length, double knee, double limit) {
  if (!(arm_length > 0.0) || !(knee > 0.0) || !(knee < limit) || !(limit <= 1.0)) {
    throw SynthError("soft reach limit: needs arm_length > 0 and 0 < knee < limit <= 1");
  }
  const double k = knee * arm_length, r = limit * arm_length;
  if (distance <= k) return distance;
  const double e = distance - k, w = r - k;
  return k + w * e / (e + w);
}

glm::dvec3 limitReach(const glm::dvec3& shoulder, const glm::dvec3& target, double arm_length,
                      double knee, double limit) {
  const glm::dvec3 d = target - shoulder;
  const double dist = glm::length(d);
  const double soft = softReachDistance(dist, arm_length, knee, limit);
  if (soft == dist) return target;
  return shoulder + d * (soft / dist);
}

double clavicleElevation(double height) {
  const double u = std::clamp(height / kClavicleFullHeight, 0.0, 1.0);
  return kClavicleMax * u * u * (3.0 - 2.0 * u);
}

glm::dmat3 clavicleRotation(Side side, double elevation) {
  // Rz(a) takes the right clavicle's lateral direction (-1, 0, 0) to (-cos a, -sin a, 0): a
  // negative angle lifts it. The left one points along +x and lifts with a positive angle.
  const double a = side == Side::Right ? -elevation : elevation;
  return eulerZXYToMatrix({0.0, 0.0, a});
}

bool TorsoVolume::contains(const glm::dvec3& p, double margin) const {
  if (p.y < bottom - margin || p.y > top + margin) return false;
  const double x = std::abs(p.x) / (half_width + margin);
  const double z = std::abs(p.z - centre_z) / (half_depth + margin);
  return std::pow(x, exponent) + std::pow(z, exponent) < 1.0;
}

TorsoVolume torsoVolume(const BodyDimensions& body) {
  // render/mesh.cpp's shirt for the default agent: widest ring 0.170 m half width, deepest
  // 0.108 m half depth, centred within 1 cm of the shoulder plane; scaled by the shoulder half
  // width like the renderer scales it.
  const double s = body.shoulder_half_width / 0.18;
  TorsoVolume t;
  t.bottom = body.hip_height;
  t.top = body.shoulder_height;
  t.half_width = 0.170 * s;
  t.half_depth = 0.108 * s;
  t.centre_z = 0.0;
  return t;
}

}  // namespace gesturelab::synth
