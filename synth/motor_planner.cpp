#include "synth/motor_planner.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <limits>

#include "synth/gesture_planner.h"
#include "synth/ik.h"
#include "synth/sectors.h"

namespace gesturelab::synth {
namespace {

constexpr double kKeyGap = 1e-3;  // s: keys on one track are at least this far apart
// s: a hold shorter than this is not held at all: the movement flows straight on (a hold key
// would make the wrist stop and start again within a few frames).
constexpr double kMinHoldKey = 0.1;
constexpr Side kSides[2] = {Side::Right, Side::Left};

const HandPose& poseFor(const KeyFrame& f, Side side, const GesturePrototype& proto) {
  const std::optional<HandPose>& p = side == Side::Right ? f.right : f.left;
  if (!p) {
    throw SynthError(f.loc, "gesture '" + proto.name + "' has no " +
                                (side == Side::Right ? "right" : "left") + "-hand pose here");
  }
  return *p;
}

}  // namespace

GestureKeys concretize(const GesturePrototype& proto, Side side, const AgentProfile& agent,
                       const Expressivity& expr, bool rest) {
  GestureKeys keys;
  const FingerCurl fist = fingerCurl(HandSpec{HandForm::Fist, ThumbForm::Default, false});
  // docs/design.md PWR: the fist blend weight is max(0, pwr) for hand shapes not marked :fixed.
  const double fist_weight = rest ? 0.0 : std::max(0.0, expr.pwr);
  for (const KeyFrame& f : proto.frames) {
    const HandPose& hp = poseFor(f, side, proto);
    KeyPose k;
    k.type = f.type;
    k.target = handToWorld(armTargetRelative(hp.arm, agent, rest ? 0.0 : expr.spc, !rest), side,
                           agent.body);
    const double theta = hp.swivel.value_or(agent.default_swivel);
    k.swivel = rest ? theta : spcSwivel(theta, expr.spc);  // §5.3, MotorPlanner stage
    k.orientation = glm::quat_cast(handOrientation(
        side, directionVector(hp.wrist.finger_base, side), directionVector(hp.wrist.palm, side)));
    k.curl = fingerCurl(hp.hand);
    if (!hp.hand.fixed)
      for (int i = 0; i < 5; ++i) k.curl[i] += fist_weight * (fist[i] - k.curl[i]);
    k.noise = hp.add_noise;
    keys.frames.push_back(k);
  }
  if (rest) {
    keys.stroke_begin = keys.stroke_end = 0;
  } else {
    keys.stroke_begin = proto.strokeBegin();
    keys.stroke_end = proto.strokeEnd();
  }
  return keys;
}

double fittsB(const AgentProfile& agent, double tmp) {
  // docs/design.md: b = (1 - 0.2 tmp) 10^-1 (the paper's §5.3 sign flipped so that tmp = +1 speeds
  // up strokes as §5.4 and the evaluation use it); 0.2 and 10^-1 are agent-profile values.
  return (1.0 - agent.tmp_gain * tmp) * agent.fitts_b0;
}

double fittsTime(const AgentProfile& agent, double b, double distance_m) {
  // §5.3: T = a + b log2(||x_n - x_{n+1}|| + 1), distances in centimetres (docs/design.md).
  return agent.fitts_a + b * std::log2(distance_m * 100.0 + 1.0);
}

double strokeDuration(const GestureKeys& g, const AgentProfile& agent, const Expressivity& expr) {
  const double b = fittsB(agent, expr.tmp) * agent.stroke_speedup;
  double t = 0;
  for (int i = g.stroke_begin; i < g.stroke_end; ++i)
    t += fittsTime(agent, b, glm::length(g.frames[i + 1].target - g.frames[i].target));
  return t;
}

double preparationDuration(const GestureKeys& g, const glm::dvec3& from, const AgentProfile& agent,
                           const Expressivity& expr) {
  const double b = fittsB(agent, expr.tmp);
  double t = 0;
  glm::dvec3 p = from;
  for (int i = 0; i <= g.stroke_begin; ++i) {
    t += fittsTime(agent, b, glm::length(g.frames[i].target - p));
    p = g.frames[i].target;
  }
  return t;
}

RepeatTiming repeatTiming(const GestureKeys& g, double amplitude, const AgentProfile& agent,
                          const Expressivity& expr) {
  const double b = fittsB(agent, expr.tmp);
  const double chord = glm::length(g.frames[g.stroke_end].target - g.frames[g.stroke_begin].target);
  if (amplitude >= 1.0) return {strokeDuration(g, agent, expr), fittsTime(agent, b, chord)};
  // A partial repeat is a beat: its return belongs to it and is as quick as the stroke.
  const double d = amplitude * chord;
  return {fittsTime(agent, b * agent.stroke_speedup, d),
          fittsTime(agent, b * agent.stroke_speedup, d)};
}

MotorPlan buildMotorPlan(const GesturePlan& plan, const GesturePrototype& rest,
                         const AgentProfile& agent, const Expressivity& expr, double duration) {
  MotorPlan mp;
  const double b = fittsB(agent, expr.tmp);
  const double b_stroke = b * agent.stroke_speedup;
  KeyPose rest_pose[2];
  for (int s = 0; s < 2; ++s) {
    rest_pose[s] = concretize(rest, kSides[s], agent, expr, true).frames.at(0);
    rest_pose[s].type = FrameType::Rest;
    mp.track[s].push_back({0.0, rest_pose[s], false});
  }
  // Appends a key, keeping the track's times strictly increasing; returns the time used.
  auto push = [&](int s, double t, const KeyPose& pose, bool noisy = false) {
    std::vector<TimedKey>& tr = mp.track[s];
    t = std::max(t, tr.back().t + kKeyGap);
    tr.push_back({t, pose, noisy});
    return t;
  };
  // Puts frames [from_frame, to_frame] of `k` between t0 (the current key) and t1, with segment
  // durations in proportion to their Fitts times.
  auto placeSpan = [&](int s, const GestureKeys& k, int from_frame, int to_frame, double t0,
                       double t1, double bb) {
    std::vector<double> dt;
    glm::dvec3 p = mp.track[s].back().pose.target;
    for (int f = from_frame; f <= to_frame; ++f) {
      dt.push_back(fittsTime(agent, bb, glm::length(k.frames[f].target - p)));
      p = k.frames[f].target;
    }
    double total = 0;
    for (double d : dt) total += d;
    const double scale = total > 0 ? (t1 - t0) / total : 0.0;
    double t = t0;
    for (int f = from_frame; f <= to_frame; ++f) {
      t = f == to_frame ? t1 : t + scale * dt[f - from_frame];
      push(s, t, k.frames[f]);
    }
  };

  const int n = static_cast<int>(plan.gestures.size());
  for (int i = 0; i < n; ++i) {
    const PlannedGesture& g = plan.gestures[i];
    AnimatedGesture ag;
    ag.prototype = g.prototype->name;
    ag.id = g.prototype->name + "@" + std::to_string(g.affiliate_word);
    ag.hands = g.prototype->hands;
    ag.tag_intensity = g.intensity;
    ag.affiliate_word = g.affiliate_word;
    ag.stroke_ends.push_back(g.stroke_end);
    for (const Repetition& r : g.repetitions) ag.stroke_ends.push_back(r.t);
    const double t_ss = g.stroke_end - g.stroke_duration;
    const double last_se = ag.stroke_ends.back();
    bool phases_done = false;

    for (int s = 0; s < 2; ++s) {
      if (!g.uses[s]) continue;
      const GestureKeys& k = g.keys[s];
      std::vector<PhaseSpan> phases;
      // Preparation: leave the current pose (rest, or the previous gesture's hold) as late as
      // the Fitts time from there allows, never before the hand's last key.
      const TimedKey last = mp.track[s].back();
      const double t_prep = preparationDuration(k, last.pose.target, agent, expr);
      const double t_ps = t_ss - t_prep;
      if (t_ps >= last.t + kMinHoldKey) push(s, t_ps, last.pose);
      const double t_ps_used = mp.track[s].back().t;
      // A stroke slower than the generic one that would start too early is shortened so that
      // the preparation keeps its minimal time (the stroke end stays on the accent).
      placeSpan(s, k, 0, k.stroke_begin, t_ps_used, std::max(t_ss, t_ps_used + kMinPreparation), b);
      phases.push_back({FrameType::Preparation, t_ps_used, mp.track[s].back().t});
      // The stroke, ending exactly on the accent (docs/design.md "Stroke sync").
      const double stroke_start = mp.track[s].back().t;
      placeSpan(s, k, k.stroke_begin + 1, k.stroke_end, stroke_start, g.stroke_end, b_stroke);
      phases.push_back({FrameType::Stroke, stroke_start, g.stroke_end});
      // Stroke expansion (§5.3 Repetition): back towards the stroke start, stroke again.
      for (const Repetition& rep : g.repetitions) {
        const RepeatTiming rt = repeatTiming(k, rep.amplitude, agent, expr);
        double rs = rep.t - rt.stroke;
        const double hold_until = rs - rt.back;
        if (hold_until < mp.track[s].back().t) {
          // Slower than the generic timing the repeat was planned on: return and stroke share
          // the time there is, in proportion.
          const double prev = mp.track[s].back().t;
          rs = prev + (rep.t - prev) * rt.back / (rt.back + rt.stroke);
        }
        if (hold_until >= mp.track[s].back().t + kMinHoldKey) {
          mp.track[s].back().noisy_segment = k.frames[k.stroke_end].noise;
          push(s, hold_until, k.frames[k.stroke_end]);
        }
        const double prep_from = mp.track[s].back().t;
        KeyPose start = k.frames[k.stroke_begin];
        if (rep.amplitude < 1.0) {
          start = k.frames[k.stroke_end];
          start.type = FrameType::StrokeStart;
          start.target += rep.amplitude * (k.frames[k.stroke_begin].target - start.target);
        }
        push(s, rs, start);
        phases.push_back({FrameType::Preparation, prep_from, rs});
        if (rep.amplitude < 1.0) {
          push(s, rep.t, k.frames[k.stroke_end]);
        } else {
          placeSpan(s, k, k.stroke_begin + 1, k.stroke_end, rs, rep.t, b_stroke);
        }
        phases.push_back({FrameType::Stroke, rs, rep.t});
      }
      // Post-stroke hold: until the hold time has passed, or until the next gesture on this
      // hand must leave when the arm does not retract.
      const int last_frame = static_cast<int>(k.frames.size()) - 1;
      int first_retraction = last_frame + 1;
      for (int f = k.stroke_end + 1; f <= last_frame; ++f)
        if (k.frames[f].type == FrameType::Retraction) {
          first_retraction = f;
          break;
        }
      double hold_end = last_se + agent.post_stroke_hold;
      int next = -1;
      for (int j = i + 1; j < n && next < 0; ++j)
        if (plan.gestures[j].uses[s]) next = j;
      if (!g.retract[s] && next >= 0) {
        const PlannedGesture& ng = plan.gestures[next];
        const glm::dvec3 hold_at = k.frames[first_retraction - 1].target;
        const double next_leave = ng.stroke_end - ng.stroke_duration -
                                  preparationDuration(ng.keys[s], hold_at, agent, expr);
        hold_end = std::min(hold_end, next_leave);
      }
      const KeyPose& se_pose = k.frames[k.stroke_end];
      // ADDNOISE on the held pose makes the hold segments noisy.
      const bool hold_noise = k.frames[first_retraction - 1].noise || se_pose.noise;
      if (g.retract[s] || hold_end - last_se >= kMinHoldKey) {
        hold_end = std::max(hold_end, last_se + kMinHoldKey);
        mp.track[s].back().noisy_segment = hold_noise;
        if (first_retraction - 1 > k.stroke_end) {
          placeSpan(s, k, k.stroke_end + 1, first_retraction - 1, last_se, hold_end, b);
        } else {
          push(s, hold_end, se_pose);
        }
        mp.track[s].back().noisy_segment = hold_noise && !g.retract[s];
      }
      phases.push_back({FrameType::PostStrokeHold, last_se, mp.track[s].back().t});
      if (g.retract[s]) {
        // Retraction frames of the prototype, then the rest pose, timed by Fitts.
        const double t0 = mp.track[s].back().t;
        double t = t0;
        glm::dvec3 p = mp.track[s].back().pose.target;
        for (int f = first_retraction; f <= last_frame; ++f) {
          t += fittsTime(agent, b, glm::length(k.frames[f].target - p));
          p = k.frames[f].target;
          t = push(s, t, k.frames[f]);
        }
        t += fittsTime(agent, b, glm::length(rest_pose[s].target - p));
        t = push(s, t, rest_pose[s]);
        phases.push_back({FrameType::Retraction, t0, t});
        ag.retracts = true;
        ag.retract_hand[s] = true;
      }
      if (!phases_done) {
        ag.phases = std::move(phases);
        phases_done = true;
      }
    }
    mp.gestures.push_back(std::move(ag));
  }
  for (int s = 0; s < 2; ++s) {
    const TimedKey last = mp.track[s].back();
    if (last.t < duration) push(s, duration, last.pose);
  }
  return mp;
}

}  // namespace gesturelab::synth
