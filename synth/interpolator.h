// Interpolator (§4, §5.3): in-between frames at the animation rate. Each wrist's position follows
// a Kochanek–Bartels spline through its timed keys (continuity min(flt, 0); at stroke-end keys
// tension max(pwr, 0) and bias -pwr, see WristTcb and docs/design.md "FLT", "PWR"); hand
// orientations are slerped, hand shapes and swivel angles blended with an ease curve; the arm is
// solved by IK every frame; ADDNOISE adds smooth seeded noise on holds.
#pragma once

#include <cstdint>
#include <vector>

#include "synth/agent.h"
#include "synth/animation.h"
#include "synth/idle.h"
#include "synth/motor_planner.h"
#include "synth/skeleton.h"

namespace gesturelab::synth {

// The Kochanek–Bartels parameters of one key of a wrist position spline (§5.3 Fluidity and
// Power). Where the paper's literal mapping contradicts its own stated intent, this project
// refines it (README "Model"; each rule is commented in the implementation):
//  - continuity = min(flt, 0) at every key: KB continuity -1 gives corners (jerky), 0 the smooth
//    Catmull-Rom case; positive continuity would give "inverted corners", a velocity jump again,
//    so positive fluidity acts through the rest phases only.
//  - at stroke-end keys, tension = max(pwr, 0) and bias = -pwr: tension 1 stops the wrist exactly
//    on the stroke end, and KB's bias > 0 is overshoot, so the sign makes power reduce overshoot
//    as §5.3 says; other keys keep tension = bias = 0.
struct WristTcb {
  double tension = 0, continuity = 0, bias = 0;
};
WristTcb wristTcb(const Expressivity& expr, FrameType key_type);

// Power's velocity profile (§5.3 "higher acceleration and deceleration magnitudes", §5.4 "rapid
// acceleration and deceleration between gesture phases"): every movement segment's spline
// parameter u in [0,1] is re-timed as w(u) = u - a sin(2 pi u) / (2 pi): slower near the keys,
// faster between them. a = 0.8 max(0, pwr): 0 (the spline's own timing) for pwr <= 0, up to 0.8
// (strong: sharp acceleration and deceleration); weak power acts through the stroke-end bias
// (overshoot) and the hand shape only — a < 0 would raise the peak acceleration too. w(0) = 0,
// w(1) = 1, w' > 0 for a < 1; every segment uses the same a, so the velocity stays continuous
// across keys; the path itself (and so the overshoot) is unchanged.
double powerProfileAmount(double pwr);
double powerProfile(double u, double a);

// Frames k = 0 .. ceil(duration * fps) - 1 at t = k / fps. Each frame first takes the idle
// motion of `idle` at its time (synth/idle.h: neck, head, clavicles and the eyelids' `blink`),
// then poses the arms from the shoulders where that motion puts them.
std::vector<AnimationFrame> interpolate(const MotorPlan& plan, const Skeleton& skeleton,
                                        const AgentProfile& agent, const Expressivity& expr,
                                        int fps, double duration, std::uint64_t seed,
                                        const IdlePlan& idle);

// Smooth, seeded noise for one hold segment, metres: zero at u = 0 and u = 1 (so the spline's
// keys are still met), a sum of two sinusoids per axis with seeded phases.
glm::dvec3 holdNoise(double t, double u, double amplitude, double frequency, std::uint64_t seed);

}  // namespace gesturelab::synth
