#include "synth/idle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "synth/error.h"

namespace gesturelab::synth {
namespace {

// A splitmix64 stream (Steele et al. 2014): the idle motion's only source of randomness.
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) {
    state_ += 0x9E3779B97F4A7C15ull;
    std::uint64_t x = state_;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    x ^= x >> 31;
    return lo + (hi - lo) * (static_cast<double>(x >> 11) * 0x1.0p-53);
  }

 private:
  std::uint64_t state_;
};

constexpr double kTwoPi = 2 * std::numbers::pi;

double sin2(double x) {
  const double s = std::sin(x);
  return s * s;
}

int requireJoint(const Skeleton& skeleton, const char* name) {
  const int j = skeleton.find(name);
  if (j < 0)
    throw SynthError(std::string("skeleton lacks the joint '") + name + "' of idle motion");
  return j;
}

}  // namespace

std::uint64_t idleSeed(const SpeechTiming& speech, std::uint64_t seed) {
  // FNV-1a over the words' text (a 0 byte after each word), then mixed with the seed.
  std::uint64_t h = 0xCBF29CE484222325ull;
  for (const SpokenWord& w : speech.words) {
    for (const char c : w.text) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001B3ull;
    h = h * 0x100000001B3ull;
  }
  return h ^ (seed * 0x9E3779B97F4A7C15ull);
}

IdlePlan planIdle(const SpeechTiming& speech, const std::vector<std::string>& word_accents,
                  double duration, std::uint64_t seed) {
  if (word_accents.size() != speech.words.size())
    throw SynthError("idle motion: " + std::to_string(word_accents.size()) + " word accents for " +
                     std::to_string(speech.words.size()) + " words");
  if (!std::isfinite(duration) || duration < 0)
    throw SynthError("idle motion: duration " + std::to_string(duration) +
                     " s is not a finite length of time");
  // One stream per component, so that e.g. the number of blinks does not shift the nods.
  const std::uint64_t base = idleSeed(speech, seed);
  Random breath(base ^ 0x1ull), blinks(base ^ 0x2ull), nods(base ^ 0x3ull);
  IdlePlan plan;
  plan.breath_period =
      breath.uniform(kBreathPeriod - kBreathPeriodJitter, kBreathPeriod + kBreathPeriodJitter);
  plan.breath_phase = breath.uniform(0, kTwoPi);

  for (double t = blinks.uniform(kBlinkFirstMin, kBlinkMaxInterval); t < duration;
       t += blinks.uniform(kBlinkMinInterval, kBlinkMaxInterval)) {
    plan.blinks.push_back({t, kBlinkDuration});
  }

  for (std::size_t w = 0; w < speech.words.size(); ++w) {
    const double jitter = nods.uniform(0.8, 1.2);  // drawn for every word: stable per word
    const SpokenWord& word = speech.words[w];
    if (word_accents[w].empty() || !(word.end > word.start)) continue;
    plan.nods.push_back({static_cast<int>(w), word.stress_time - kNodLead, kNodAmplitude * jitter});
  }
  return plan;
}

double blinkClosure(double since, double duration) {
  if (!(since > 0) || !(since < duration)) return 0;
  // The close and shut times are fixed; the opening takes the rest of the blink.
  const double open = std::max(duration - kBlinkClose - kBlinkShut, 1e-6);
  if (since < kBlinkClose) return sin2(0.5 * std::numbers::pi * since / kBlinkClose);
  if (since < kBlinkClose + kBlinkShut) return 1.0;
  return 1.0 - sin2(0.5 * std::numbers::pi * (since - kBlinkClose - kBlinkShut) / open);
}

double nodShape(double since) {
  if (!(since > 0) || !(since < kNodDuration)) return 0;
  if (since < kNodRise) return sin2(0.5 * std::numbers::pi * since / kNodRise);
  return 1.0 - sin2(0.5 * std::numbers::pi * (since - kNodRise) / (kNodDuration - kNodRise));
}

IdlePose idleAt(const IdlePlan& plan, double t) {
  IdlePose p;
  // Raised cosine: 0 exhaled .. 1 inhaled, smooth at both ends of the cycle.
  p.breath = 0.5 * (1.0 - std::cos(kTwoPi * t / plan.breath_period + plan.breath_phase));
  p.shoulder_rise = p.breath * kBreathShoulderRise;
  for (const Blink& b : plan.blinks)
    p.blink = std::max(p.blink, blinkClosure(t - b.start, b.duration));
  for (const Nod& n : plan.nods) p.nod = std::max(p.nod, n.amplitude * nodShape(t - n.start));
  return p;
}

void applyIdle(const Skeleton& skeleton, const IdlePose& idle, Pose& pose) {
  if (pose.local.size() != skeleton.joints.size())
    throw SynthError("idle motion: the pose does not fit the skeleton");
  const auto at = [&](const char* name) {
    return static_cast<std::size_t>(requireJoint(skeleton, name));
  };
  // Nod: flexion about +x (chin down), shared by the neck and the head.
  pose.local[at("neck")] = eulerZXYToMatrix({kNodNeckShare * idle.nod, 0.0, 0.0});
  pose.local[at("head")] = eulerZXYToMatrix({(1.0 - kNodNeckShare) * idle.nod, 0.0, 0.0});
  // Shoulder rise: each clavicle turns about +z so that its lateral end (the shoulder joint,
  // |offset.x| metres out) rises by shoulder_rise; the right clavicle points to -x, so it turns
  // the other way.
  for (const char* name : {"r_shoulder", "l_shoulder"}) {
    const Joint& shoulder = skeleton.joints[at(name)];
    const double lateral = std::abs(shoulder.offset.x);
    if (!(lateral > 0)) continue;
    const double angle = std::asin(std::clamp(idle.shoulder_rise / lateral, -1.0, 1.0));
    const double sign = shoulder.offset.x < 0 ? -1.0 : 1.0;
    pose.local[static_cast<std::size_t>(shoulder.parent)] =
        eulerZXYToMatrix({0.0, 0.0, sign * angle});
  }
}

}  // namespace gesturelab::synth
