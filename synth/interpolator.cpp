#include "synth/interpolator.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <numbers>

#include "synth/ik.h"
#include "synth/tcb.h"

namespace gesturelab::synth {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

double unitFromBits(std::uint64_t x) { return static_cast<double>(x >> 11) * 0x1.0p-53; }

double ease(double u) { return u * u * (3.0 - 2.0 * u); }

struct HandTrack {
  TcbSpline spline;
  std::vector<double> times;
};

}  // namespace

WristTcb wristTcb(const Expressivity& expr, FrameType key_type) {
  WristTcb p;
  // §5.3 Fluidity, cont = flt, limited to [-1, 0] (see interpolator.h).
  p.continuity = std::min(expr.flt, 0.0);
  if (key_type == FrameType::StrokeEnd) {
    // §5.3 Power: "tense movements should exhibit less overshoot". Tension = pwr for pwr >= 0
    // (tension 1 stops the wrist on the stroke end); negative tension is not used, since a
    // slack spline makes the stroke speed up into its end, the opposite of a weak movement.
    // Bias with KB's sign convention (b > 0 overshoots): bias = -pwr, so that powerful strokes
    // overshoot less and weak ones more.
    p.tension = std::max(expr.pwr, 0.0);
    p.bias = -expr.pwr;
  }
  return p;
}

double powerProfileAmount(double pwr) { return 0.8 * std::max(0.0, pwr); }

double powerProfile(double u, double a) {
  return u - a * std::sin(2 * std::numbers::pi * u) / (2 * std::numbers::pi);
}

glm::dvec3 holdNoise(double t, double u, double amplitude, double frequency, std::uint64_t seed) {
  const double window = std::pow(std::sin(std::numbers::pi * std::clamp(u, 0.0, 1.0)), 2);
  glm::dvec3 n(0.0);
  std::uint64_t state = seed;
  for (int axis = 0; axis < 3; ++axis) {
    double v = 0;
    for (int h = 0; h < 2; ++h) {
      state = splitmix64(state);
      const double phase = 2 * std::numbers::pi * unitFromBits(state);
      state = splitmix64(state);
      const double f = frequency * (0.7 + 0.6 * unitFromBits(state)) * (h + 1);
      v += std::sin(2 * std::numbers::pi * f * t + phase) / (h + 1);
    }
    n[axis] = v / 1.5;
  }
  return amplitude * window * n;
}

std::vector<AnimationFrame> interpolate(const MotorPlan& plan, const Skeleton& skeleton,
                                        const AgentProfile& agent, const Expressivity& expr,
                                        int fps, double duration, std::uint64_t seed,
                                        const IdlePlan& idle) {
  const Side sides[2] = {Side::Right, Side::Left};
  const char* wrist_name[2] = {"r_wrist", "l_wrist"};
  const char* elbow_name[2] = {"r_elbow", "l_elbow"};
  const char* shoulder_name[2] = {"r_shoulder", "l_shoulder"};
  int wrist_j[2], elbow_j[2], shoulder_j[2];
  for (int s = 0; s < 2; ++s) {
    wrist_j[s] = skeleton.find(wrist_name[s]);
    elbow_j[s] = skeleton.find(elbow_name[s]);
    shoulder_j[s] = skeleton.find(shoulder_name[s]);
    if (wrist_j[s] < 0 || elbow_j[s] < 0 || shoulder_j[s] < 0)
      throw SynthError("skeleton lacks the arm joints the interpolator drives");
  }
  const Pose rest = restPose(skeleton);
  const std::vector<glm::dvec3> rest_world = forwardKinematics(skeleton, rest);
  ArmChain chain[2];
  for (int s = 0; s < 2; ++s) {
    chain[s].shoulder = rest_world[shoulder_j[s]];
    chain[s].upper = agent.body.upper_arm;
    chain[s].lower = agent.body.forearm;
    chain[s].side = s == 0 ? -1.0 : 1.0;
  }

  // §5.3 Fluidity and Power on the wrist position spline (wristTcb) and its timing (powerProfile).
  const double profile = powerProfileAmount(expr.pwr);
  HandTrack tracks[2];
  for (int s = 0; s < 2; ++s) {
    std::vector<TcbKey> keys;
    for (size_t i = 0; i < plan.track[s].size(); ++i) {
      const TimedKey& k = plan.track[s][i];
      // A key that ends a hold (the hand was still since the previous key) starts the next
      // movement from rest.
      const bool stop = i > 0 && k.pose.target == plan.track[s][i - 1].pose.target;
      const WristTcb tcb = wristTcb(expr, k.pose.type);
      keys.push_back({k.t, k.pose.target, tcb.tension, tcb.continuity, tcb.bias, stop});
      tracks[s].times.push_back(k.t);
    }
    tracks[s].spline = TcbSpline(std::move(keys));
  }

  const int count = static_cast<int>(std::ceil(duration * fps - 1e-9));
  std::vector<AnimationFrame> frames;
  frames.reserve(count);
  Pose pose = rest;
  std::vector<glm::dvec3> world;
  for (int f = 0; f < count; ++f) {
    const double t = static_cast<double>(f) / fps;
    AnimationFrame frame;
    frame.t = t;
    {
      // Idle motion (docs/design.md "Idle motion"): head, neck and clavicles, and the eyelids;
      // the arm IK then starts from the shoulders where the clavicles put them.
      const IdlePose idle_pose = idleAt(idle, t);
      applyIdle(skeleton, idle_pose, pose);
      frame.blink = idle_pose.blink;
      world = forwardKinematics(skeleton, pose);
      for (int s = 0; s < 2; ++s) chain[s].shoulder = world[shoulder_j[s]];
    }
    for (int s = 0; s < 2; ++s) {
      const std::vector<TimedKey>& track = plan.track[s];
      const std::vector<double>& times = tracks[s].times;
      // Segment [i, i+1] containing t.
      int i = static_cast<int>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
      i = std::clamp(i, 0, static_cast<int>(times.size()) - 1);
      const int j = std::min(i + 1, static_cast<int>(times.size()) - 1);
      const double span = times[j] - times[i];
      const double u = span > 0 ? std::clamp((t - times[i]) / span, 0.0, 1.0) : 0.0;
      const double e = ease(u);
      const KeyPose& a = track[i].pose;
      const KeyPose& b = track[j].pose;
      const double tw = span > 0 ? times[i] + span * powerProfile(u, profile) : t;
      glm::dvec3 target = tracks[s].spline.eval(tw);
      if (track[i].noisy_segment && j != i) {
        target += holdNoise(t, u, agent.noise_amplitude, agent.noise_frequency,
                            seed * 0x100000001B3ull + static_cast<std::uint64_t>(s * 7919 + i));
      }
      const double swivel = a.swivel + e * (b.swivel - a.swivel);
      const glm::dquat q = glm::slerp(a.orientation, b.orientation, e);
      FingerCurl curl;
      for (int c = 0; c < 5; ++c) curl[c] = a.curl[c] + e * (b.curl[c] - a.curl[c]);
      const ArmSolution arm = solveArmIK(chain[s], target, swivel);
      setArmPose(skeleton, pose, sides[s], arm.elbow, arm.wrist, glm::mat3_cast(q));
      setHandCurl(skeleton, pose, sides[s], curl);
      frame.curl[s] = curl;
      double closure = 0;
      for (double c : curl) closure += c;
      frame.hand_closure[s] = closure / 5.0;
    }
    world = forwardKinematics(skeleton, pose);
    frame.root = pose.root;
    for (int s = 0; s < 2; ++s) {
      frame.wrist[s] = world[wrist_j[s]];
      frame.elbow[s] = world[elbow_j[s]];
      frame.shoulder[s] = world[shoulder_j[s]];
    }
    frame.euler.resize(skeleton.joints.size());
    for (size_t jn = 0; jn < skeleton.joints.size(); ++jn)
      frame.euler[jn] = matrixToEulerZXY(pose.local[jn]);
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace gesturelab::synth
