#include "synth/interpolator.h"

#include <algorithm>
#include <cmath>
#include <glm/gtc/quaternion.hpp>
#include <numbers>

#include "synth/ik.h"
#include "synth/joint_limits.h"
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
  std::vector<std::pair<double, double>> phases;  // [start, end] of each phase, seconds
  std::vector<double> stroke_ends;                // seconds
};

// The phases of a track as spans between its phase-boundary keys: stroke starts and ends, rest
// keys and the two keys of every hold (a key at the same target as its neighbour). The keys in
// between (a stroke's or retraction's pass-through keys) belong to the span around them.
std::vector<std::pair<double, double>> phaseSpans(const std::vector<TimedKey>& track) {
  std::vector<std::pair<double, double>> spans;
  double start = -1;
  for (size_t i = 0; i < track.size(); ++i) {
    const TimedKey& k = track[i];
    const bool hold = (i > 0 && track[i - 1].pose.target == k.pose.target) ||
                      (i + 1 < track.size() && track[i + 1].pose.target == k.pose.target);
    const bool boundary = hold || k.pose.type == FrameType::StrokeStart ||
                          k.pose.type == FrameType::StrokeEnd || k.pose.type == FrameType::Rest ||
                          i == 0 || i + 1 == track.size();
    if (!boundary) continue;
    if (start >= 0 && k.t > start) spans.emplace_back(start, k.t);
    start = k.t;
  }
  return spans;
}

// The stroke-end times of a track, seconds.
std::vector<double> strokeEnds(const std::vector<TimedKey>& track) {
  std::vector<double> ends;
  for (const TimedKey& k : track)
    if (k.pose.type == FrameType::StrokeEnd) ends.push_back(k.t);
  return ends;
}

// The spline time for time t (s): re-timed by powerProfile over the whole phase t lies in
// (docs/design.md "PWR").
double powerTime(const HandTrack& track, double t, double a) {
  if (a == 0.0) return t;
  for (const auto& [t0, t1] : track.phases) {
    if (t > t0 && t < t1) return t0 + (t1 - t0) * powerProfile((t - t0) / (t1 - t0), a);
  }
  return t;
}

// The wrist target of hand track `track` at time t (s): the spline at the power-re-timed time,
// and for flt > 0 its average under a Gaussian window of standard deviation fluidSmoothing(flt)
// centred on t (docs/design.md "FLT"), by quadrature over +-2.5 sigma; within 3 sigma of a
// stroke end the window shrinks to a third of the distance to it.
glm::dvec3 wristTarget(const HandTrack& track, double t, double profile, double sigma) {
  // The window narrows to nothing at each stroke end, so that the wrist still passes through the
  // stroke-end pose on the accent (docs/design.md "Stroke sync").
  for (double end : track.stroke_ends) sigma = std::min(sigma, std::abs(t - end) / 3.0);
  if (sigma <= 0.0) return track.spline.eval(powerTime(track, t, profile));
  constexpr int kTaps = 8;  // on each side
  glm::dvec3 sum(0.0);
  double weights = 0;
  for (int k = -kTaps; k <= kTaps; ++k) {
    const double x = 2.5 * k / kTaps;  // in sigmas
    const double w = std::exp(-0.5 * x * x);
    sum += w * track.spline.eval(powerTime(track, t + x * sigma, profile));
    weights += w;
  }
  return sum / weights;
}

}  // namespace

double fluidSmoothing(double flt) { return kFluidSmoothing * std::max(0.0, flt); }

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
  const double smoothing = fluidSmoothing(expr.flt);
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
    tracks[s].phases = phaseSpans(plan.track[s]);
    tracks[s].stroke_ends = strokeEnds(plan.track[s]);
  }

  const int count = static_cast<int>(std::ceil(duration * fps - 1e-9));
  std::vector<AnimationFrame> frames;
  frames.reserve(count);
  Pose pose = rest;
  std::vector<glm::dvec3> world;
  const int clavicle_j[2] = {skeleton.find("r_clavicle"), skeleton.find("l_clavicle")};
  if (clavicle_j[0] < 0 || clavicle_j[1] < 0)
    throw SynthError("skeleton lacks the clavicles the interpolator drives");
  glm::dmat3 breath_clavicle[2] = {glm::dmat3(1.0), glm::dmat3(1.0)};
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
      for (int s = 0; s < 2; ++s) {
        chain[s].shoulder = world[shoulder_j[s]];
        breath_clavicle[s] = pose.local[static_cast<std::size_t>(clavicle_j[s])];
      }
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
      glm::dvec3 target = wristTarget(tracks[s], t, profile, smoothing);
      if (track[i].noisy_segment && j != i) {
        target += holdNoise(t, u, agent.noise_amplitude, agent.noise_frequency,
                            seed * 0x100000001B3ull + static_cast<std::uint64_t>(s * 7919 + i));
      }
      const double swivel = a.swivel + e * (b.swivel - a.swivel);
      const glm::dquat q = glm::slerp(a.orientation, b.orientation, e);
      FingerCurl curl;
      for (int c = 0; c < 5; ++c) curl[c] = a.curl[c] + e * (b.curl[c] - a.curl[c]);
      // docs/design.md "Clavicle", "Joint limits": the clavicle lifts for targets above the
      // shoulder and the IK starts from the shoulder where it puts it; the swivel keeps the
      // shoulder in its range and the wrist's rotation is clamped to its range.
      // (On top of the breathing's rise of the clavicle.)
      const glm::dmat3 clavicle =
          breath_clavicle[s] *
          clavicleRotation(sides[s], clavicleElevation(target.y - chain[s].shoulder.y));
      ArmChain arm_chain = chain[s];
      arm_chain.shoulder = shoulderPosition(skeleton, pose, sides[s], clavicle);
      target = limitReach(arm_chain.shoulder, target, arm_chain.upper + arm_chain.lower,
                          kFrameReachKnee, kFrameReachLimit);
      const ArmSolution arm = solveArmIK(arm_chain, target, limitSwivel(arm_chain, target, swivel));
      setArmPose(skeleton, pose, sides[s], clavicle, arm.elbow, arm.wrist, glm::mat3_cast(q), true);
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
