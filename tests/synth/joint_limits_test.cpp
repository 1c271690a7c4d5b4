// Tests for the body's limits (synth/joint_limits.h, docs/design.md "Joint limits", "Reach",
// "Clavicle", "Torso volume") and the clavicle-aware arm pose setter (synth/skeleton.h).
#include "synth/joint_limits.h"

#include <gtest/gtest.h>

#include <cmath>
#include <glm/geometric.hpp>
#include <random>
#include <string>

#include "synth/error.h"
#include "synth/ik.h"
#include "synth/skeleton.h"

namespace gesturelab::synth {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

double matDiff(const glm::dmat3& a, const glm::dmat3& b) {
  double d = 0;
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) d = std::max(d, std::abs(a[c][r] - b[c][r]));
  return d;
}

bool insideWristRange(const WristAngles& a, double slack = 1e-9) {
  const WristRange r = wristRange();
  return a.flexion <= r.flexion_max + slack && a.flexion >= -r.extension_max - slack &&
         a.deviation <= r.ulnar_max + slack && a.deviation >= -r.radial_max - slack &&
         a.pronation <= r.pronation_max + slack && a.pronation >= -r.supination_max - slack;
}

TEST(JointLimits, WristAnglesRoundTripAndHaveTheirAnatomicalSense) {
  for (Side side : {Side::Right, Side::Left}) {
    SCOPED_TRACE(side == Side::Right ? "right" : "left");
    const WristAngles cases[] = {{0.3, 0.1, -0.4}, {-0.5, -0.2, 0.9}, {1.0, 0.4, 0.2}, {0, 0, 0}};
    for (const WristAngles& a : cases) {
      const WristAngles b = wristAngles(side, wristRotation(side, a));
      EXPECT_NEAR(a.flexion, b.flexion, 1e-12);
      EXPECT_NEAR(a.deviation, b.deviation, 1e-12);
      EXPECT_NEAR(a.pronation, b.pronation, 1e-12);
    }
    // Flexion moves the fingers (rest direction -y) towards the palm; ulnar deviation away from
    // the thumb (+z at rest); pronation turns the palm backwards (-z).
    const glm::dvec3 fingers(0, -1, 0), thumb(0, 0, 1), palm = restPalmNormal(side);
    EXPECT_GT(glm::dot(wristRotation(side, {0.4, 0, 0}) * fingers, palm), 0.3);
    EXPECT_GT(glm::dot(wristRotation(side, {0, 0.4, 0}) * fingers, -thumb), 0.3);
    EXPECT_GT(glm::dot(wristRotation(side, {0, 0, 0.4}) * palm, glm::dvec3(0, 0, -1)), 0.3);
  }
}

TEST(JointLimits, ClampWristKeepsRotationsInsideTheRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.5, 2.5);
  int clamped = 0;
  for (Side side : {Side::Right, Side::Left}) {
    // Inside the range: unchanged.
    const glm::dmat3 inside = wristRotation(side, {0.5, 0.2, -0.6});
    EXPECT_LT(matDiff(clampWrist(side, inside), inside), 1e-15);
    for (int i = 0; i < 200; ++i) {
      const glm::dmat3 m = eulerZXYToMatrix({angle(rng) * 0.6, angle(rng), angle(rng)});
      const glm::dmat3 c = clampWrist(side, m);
      EXPECT_TRUE(insideWristRange(wristAngles(side, c)));
      EXPECT_NEAR(glm::determinant(c), 1.0, 1e-12);
      if (!insideWristRange(wristAngles(side, m))) ++clamped;
    }
  }
  EXPECT_GT(clamped, 100);  // the table really exercised the clamp
}

TEST(JointLimits, ShoulderAnglesOfTheUpperArm) {
  struct Case {
    glm::dvec3 u;  // for the left arm (side +1)
    double elevation, extension, adduction;
  };
  const Case cases[] = {
      {{0, -1, 0}, 0, 0, 0},      // hanging
      {{0, 0, 1}, 90, -90, 0},    // straight forward
      {{1, 0, 0}, 90, 0, -90},    // abducted sideways
      {{0, -1, -1}, 45, 45, 0},   // behind the body
      {{-1, 0, 1}, 90, -45, 45},  // forward and across the body
      {{0, 1, 0}, 180, 0, 0},     // straight up
  };
  for (const Case& c : cases) {
    for (double side : {1.0, -1.0}) {
      const glm::dvec3 u(side * c.u.x, c.u.y, c.u.z);
      const ShoulderAngles a = shoulderAngles(side, u);
      EXPECT_NEAR(a.elevation, c.elevation * kDeg, 1e-9) << side;
      EXPECT_NEAR(a.extension, c.extension * kDeg, 1e-9) << side;
      EXPECT_NEAR(a.adduction, c.adduction * kDeg, 1e-9) << side;
    }
  }
  EXPECT_EQ(shoulderExcess(shoulderAngles(1.0, {0, -1, 0})), 0.0);
  EXPECT_NEAR(shoulderExcess(shoulderAngles(1.0, {0, 0, -1})),
              90 * kDeg - shoulderRange().extension_max, 1e-9);
  EXPECT_THROW(shoulderAngles(1.0, {0, 0, 0}), SynthError);
}

TEST(JointLimits, LimitSwivelFindsAnInRangeElbowNearTheRequestedOne) {
  ArmChain chain;
  chain.shoulder = {-0.18, 1.42, 0.0};
  chain.side = -1.0;
  // A wrist in front of the chest, near the midline: some swivels put the elbow across the body
  // or behind it; the limited swivel never does.
  const glm::dvec3 targets[] = {{0.02, 1.30, 0.20},
                                {-0.05, 1.20, 0.12},
                                {-0.20, 1.10, 0.30},
                                {-0.20, 1.05, -0.12},
                                {0.20, 1.40, 0.20}};
  int outside = 0;
  for (const glm::dvec3& t : targets) {
    for (double sw : {-1.5, -0.8, 0.0, 0.5, 1.2, 2.5}) {
      const double limited = limitSwivel(chain, t, sw);
      const ArmSolution s = solveArmIK(chain, t, limited);
      EXPECT_EQ(shoulderExcess(shoulderAngles(chain.side, s.elbow - chain.shoulder)), 0.0)
          << "target " << t.x << " " << t.y << " " << t.z << " swivel " << sw;
      const ArmSolution asked = solveArmIK(chain, t, sw);
      if (shoulderExcess(shoulderAngles(chain.side, asked.elbow - chain.shoulder)) == 0.0) {
        EXPECT_EQ(limited, sw);
      } else {
        ++outside;
      }
    }
  }
  EXPECT_GE(outside, 2);  // the table really asks for swivels outside the range
}

TEST(JointLimits, SoftReachIsIdentityBelowTheKneeAndStrictlyIncreasingBelowTheLimit) {
  const double arm = 0.55, knee = kReachKnee * arm, limit = kReachLimit * arm;
  for (double d : {0.0, 0.1, 0.3, knee}) EXPECT_DOUBLE_EQ(softReachDistance(d, arm), d);
  double prev = softReachDistance(knee, arm);
  for (double d = knee + 0.01; d < 3.0; d += 0.01) {
    const double s = softReachDistance(d, arm);
    EXPECT_GT(s, prev) << d;  // a farther target stays farther
    EXPECT_LT(s, limit) << d;
    EXPECT_LE(s, d) << d;
    prev = s;
  }
  // Slope 1 at the knee (continuous first derivative).
  const double h = 1e-7;
  EXPECT_NEAR((softReachDistance(knee + h, arm) - knee) / h, 1.0, 1e-5);
  // limitReach moves the target along the shoulder->target line only.
  const glm::dvec3 shoulder(-0.18, 1.42, 0.0), target(-0.78, 0.93, 0.33);
  const glm::dvec3 l = limitReach(shoulder, target, arm);
  EXPECT_LT(glm::length(glm::cross(l - shoulder, target - shoulder)), 1e-12);
  EXPECT_GT(glm::dot(l - shoulder, target - shoulder), 0.0);
  EXPECT_LT(glm::length(l - shoulder), limit);
  EXPECT_EQ(limitReach(shoulder, shoulder + glm::dvec3(0, 0, 0.3), arm),
            shoulder + glm::dvec3(0, 0, 0.3));
  EXPECT_THROW(softReachDistance(0.5, 0.0), SynthError);
  EXPECT_THROW(softReachDistance(0.5, arm, 0.9, 0.8), SynthError);
}

TEST(JointLimits, ClavicleRisesWithTheTargetAndLiftsTheShoulder) {
  EXPECT_EQ(clavicleElevation(-0.3), 0.0);
  EXPECT_EQ(clavicleElevation(0.0), 0.0);
  EXPECT_DOUBLE_EQ(clavicleElevation(kClavicleFullHeight), kClavicleMax);
  EXPECT_DOUBLE_EQ(clavicleElevation(1.0), kClavicleMax);
  double prev = 0;
  for (double h = 0.01; h <= kClavicleFullHeight; h += 0.01) {
    EXPECT_GT(clavicleElevation(h), prev) << h;
    prev = clavicleElevation(h);
  }
  const Skeleton skel = Skeleton::build(BodyDimensions{});
  const Pose rest = restPose(skel);
  for (Side side : {Side::Right, Side::Left}) {
    const glm::dvec3 s0 = shoulderPosition(skel, rest, side, glm::dmat3(1.0));
    EXPECT_LT(glm::length(s0 - restShoulderPosition(BodyDimensions{}, side)), 1e-12);
    const glm::dvec3 s1 = shoulderPosition(skel, rest, side, clavicleRotation(side, kClavicleMax));
    EXPECT_GT(s1.y, s0.y + 0.02);                       // lifted by a few centimetres
    EXPECT_LT(std::abs(s1.x), std::abs(s0.x) + 1e-12);  // and not pushed outwards
  }
}

TEST(JointLimits, SetArmPoseWithClavicleAndClampedWrist) {
  const Skeleton skel = Skeleton::build(BodyDimensions{});
  for (Side side : {Side::Right, Side::Left}) {
    const std::string p = side == Side::Right ? "r_" : "l_";
    Pose pose = restPose(skel);
    const glm::dmat3 clav = clavicleRotation(side, 0.2);
    ArmChain chain;
    chain.side = side == Side::Right ? -1.0 : 1.0;
    chain.shoulder = shoulderPosition(skel, pose, side, clav);
    const glm::dvec3 target = chain.shoulder + glm::dvec3(0.05 * chain.side, 0.15, 0.3);
    const ArmSolution s = solveArmIK(chain, target, 0.6);
    ASSERT_TRUE(s.reached);
    // A hand orientation far outside the wrist's range: fingers pointing back at the elbow.
    const glm::dmat3 hand = handOrientation(side, {0, -0.2, -1}, {0, 1, 0});
    setArmPose(skel, pose, side, clav, s.elbow, s.wrist, hand, true);
    std::vector<glm::dmat3> rot;
    const auto pos = forwardKinematics(skel, pose, &rot);
    EXPECT_LT(
        glm::length(pos[static_cast<std::size_t>(skel.find(p + "shoulder"))] - chain.shoulder),
        1e-12);
    EXPECT_LT(glm::length(pos[static_cast<std::size_t>(skel.find(p + "elbow"))] - s.elbow), 1e-9);
    EXPECT_LT(glm::length(pos[static_cast<std::size_t>(skel.find(p + "wrist"))] - s.wrist), 1e-9);
    const glm::dmat3& w = pose.local[static_cast<std::size_t>(skel.find(p + "wrist"))];
    EXPECT_TRUE(insideWristRange(wristAngles(side, w)));
    EXPECT_GT(matDiff(rot[static_cast<std::size_t>(skel.find(p + "wrist"))], hand), 0.1);
    EXPECT_LT(matDiff(pose.local[static_cast<std::size_t>(skel.find(p + "clavicle"))], clav),
              1e-15);
    // Without clamping the hand orientation is met exactly.
    setArmPose(skel, pose, side, clav, s.elbow, s.wrist, hand, false);
    forwardKinematics(skel, pose, &rot);
    EXPECT_LT(matDiff(rot[static_cast<std::size_t>(skel.find(p + "wrist"))], hand), 1e-9);
  }
}

TEST(JointLimits, TorsoVolumeMatchesTheTrunk) {
  const BodyDimensions body;
  const TorsoVolume t = torsoVolume(body);
  EXPECT_DOUBLE_EQ(t.bottom, body.hip_height);
  EXPECT_DOUBLE_EQ(t.top, body.shoulder_height);
  const double mid = 0.5 * (t.bottom + t.top);
  EXPECT_TRUE(t.contains({0, mid, 0}));
  EXPECT_TRUE(t.contains({0.16, mid, 0}));
  EXPECT_TRUE(t.contains({0, mid, 0.10}));
  EXPECT_FALSE(t.contains({0, mid, 0.12}));
  EXPECT_TRUE(t.contains({0, mid, 0.12}, 0.02));  // the margin grows the volume
  EXPECT_FALSE(t.contains({0.18, mid, 0}));
  EXPECT_FALSE(t.contains({0, t.bottom - 0.01, 0}));
  EXPECT_FALSE(t.contains({0, t.top + 0.01, 0}));
  EXPECT_FALSE(t.contains({0.14, 1.22, 0.20}));  // deictic_self's hands, in front of the chest
  BodyDimensions wide = body;
  wide.shoulder_half_width = 0.24;
  EXPECT_TRUE(torsoVolume(wide).contains({0.18, mid, 0}));
}

}  // namespace
}  // namespace gesturelab::synth
