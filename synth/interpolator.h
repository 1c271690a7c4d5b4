// Interpolator (§4, §5.3): in-between frames at the animation rate. Each wrist's position follows
// a Kochanek–Bartels spline through its timed keys (continuity min(flt, 0); at stroke-end keys
// tension max(pwr, 0) and bias -pwr, see WristTcb and docs/design.md "FLT", "PWR"),
// re-timed over strokes by power and smoothed in time by high fluidity; hand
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
//    so positive fluidity acts through the rest phases, the transitions and fluidSmoothing.
//  - at stroke-end keys, tension = max(pwr, 0) and bias = -pwr: tension 1 stops the wrist
//    exactly on the stroke end, and KB's bias > 0 is overshoot, so the sign makes power reduce
//    overshoot as §5.3 says (a weak stroke runs on past its end and settles back during the
//    hold); negative tension is not used, a slack spline speeds the stroke up into its end;
//    other keys keep tension = bias = 0.
struct WristTcb {
  double tension = 0, continuity = 0, bias = 0;
};
WristTcb wristTcb(const Expressivity& expr, FrameType key_type);

// Power's velocity profile (§5.3 "higher acceleration and deceleration magnitudes", §5.4 "rapid
// acceleration and deceleration between gesture phases"): the time u in [0,1] through a whole
// phase (the span between two phase-boundary keys: stroke starts and ends, rest keys, the keys
// of a hold; pass-through keys inside a stroke or retraction included) is re-timed as
// w(u) = u - a sin(2 pi u) / (2 pi): slow out of the phase's first key, fast in its middle,
// braking into its end. a = 0.8 max(0, pwr): 0 (the spline's own timing) for pwr <= 0, up to
// 0.8 (strong). Weak power has kinematics of its own elsewhere: slower strokes and preparations
// (strokeFittsB, preparationDuration), more overshoot (the bias) and a relaxed hand
// (docs/design.md "PWR"); a < 0 would raise the peak acceleration. w(0) = 0, w(1) = 1, w' > 0
// for a < 1; the path itself is unchanged.
double powerProfileAmount(double pwr);

// High fluidity (docs/design.md "FLT"): the wrist path is smoothed in time, each frame's target
// being the Gaussian-weighted mean of the spline over a window of standard deviation
// fluidSmoothing(flt) = kFluidSmoothing * max(0, flt) seconds around it, narrowing to nothing
// at each stroke end (the wrist still meets the stroke-end pose on the accent). Zero-phase
// (symmetric), so the timing is kept; corners and stops are rounded (coarticulation) and the
// jerk falls.
inline constexpr double kFluidSmoothing = 0.08;  // s, sigma at flt = 1
double fluidSmoothing(double flt);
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
