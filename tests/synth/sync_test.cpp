// Stroke synchronisation (docs/design.md "Stroke sync"): every stroke end lies on the onset of a
// stressed vowel — the first on its accent's — and the animated wrist is at the stroke-end pose
// then.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "synth/gesture_planner.h"
#include "synth/motor_planner.h"
#include "synth/planning.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

using testing::builtinLexicon;
using testing::defaultAgent;

double distanceToSegment(const glm::dvec3& p, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 ab = b - a;
  const double len2 = glm::dot(ab, ab);
  const double u = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return glm::length(p - (a + u * ab));
}

std::vector<Expressivity> settings() {
  std::vector<Expressivity> out;
  for (double v : {-1.0, 0.0, 1.0}) {
    for (const char* dim : {"spc", "tmp", "flt", "pwr", "rep"}) {
      Expressivity e = defaultAgent().defaults;
      e.oac = 1.0;
      e[dim] = v;
      out.push_back(e);
    }
  }
  return out;
}

TEST(StrokeSync, StrokeEndsOnStressedVowels) {
  for (const std::string& name : testing::builtinUtteranceNames()) {
    const auto& u = testing::utterance(name);
    for (const Expressivity& e : settings()) {
      const Animation a = testing::synthesizeBuiltin(name, e);
      const double frame = 1.0 / a.fps;
      ASSERT_FALSE(a.gestures.empty()) << name;
      for (const AnimatedGesture& g : a.gestures) {
        const SpokenWord& w = u.speech.words.at(g.affiliate_word);
        // The affiliate is an accented word; its stroke ends on its stressed vowel.
        EXPECT_NEAR(g.stroke_ends.front(), w.stress_time, frame) << name << " " << g.id;
        bool in_vowel = false;
        for (int si : w.syllables)
          in_vowel =
              in_vowel || std::abs(u.speech.syllables[si].vowel_onset - w.stress_time) < 1e-9;
        EXPECT_TRUE(in_vowel) << name << " " << g.id << ": stress time is no vowel onset";
        for (double r : g.stroke_ends) {
          double best = 1e9;
          for (const Syllable& s : u.speech.syllables)
            if (s.stress >= 1) best = std::min(best, std::abs(s.vowel_onset - r));
          EXPECT_LE(best, frame) << name << " " << g.id << " stroke end " << r;
        }
      }
    }
  }
}

TEST(StrokeSync, WristIsAtTheStrokeEndPoseOnTheAccent) {
  for (const std::string& name : testing::builtinUtteranceNames()) {
    const auto& u = testing::utterance(name);
    for (const Expressivity& e : settings()) {
      const GesturePlan plan = planGestures(u.apml, u.speech, builtinLexicon(), defaultAgent(), e);
      const MotorPlan mp =
          buildMotorPlan(plan, builtinLexicon().rest(), defaultAgent(), e, u.speech.duration);
      // Sampled finely, so that a corner (flt = -1) is not cut by the frame sampling.
      const Animation a = testing::synthesizeBuiltin(name, e, 200);
      for (size_t gi = 0; gi < plan.gestures.size(); ++gi) {
        const PlannedGesture& g = plan.gestures[gi];
        for (int s = 0; s < 2; ++s) {
          if (!g.uses[s]) continue;
          const glm::dvec3 target = g.keys[s].frames[g.keys[s].stroke_end].target;
          // The key exists at exactly the stroke-end time...
          bool keyed = false;
          for (const TimedKey& k : mp.track[s])
            keyed = keyed || (std::abs(k.t - g.stroke_end) < 1e-9 &&
                              glm::length(k.pose.target - target) < 1e-12);
          EXPECT_TRUE(keyed) << name << " gesture " << gi;
          // ...and the animated wrist passes through the stroke-end pose within one 25 fps frame
          // of the accent (within 2 mm; unreachable targets excepted).
          const double reach = defaultAgent().body.upper_arm + defaultAgent().body.forearm;
          const int n = static_cast<int>(a.frames.size());
          const int kc = static_cast<int>(std::lround(g.stroke_end * a.fps));
          if (kc >= n - 1) continue;
          if (glm::length(target - a.frames[kc].shoulder[s]) > reach - 1e-6) continue;
          const int window = a.fps / 25;
          double best = 1e9;
          for (int k = std::max(0, kc - window); k + 1 < n && k <= kc + window; ++k)
            best = std::min(
                best, distanceToSegment(target, a.frames[k].wrist[s], a.frames[k + 1].wrist[s]));
          EXPECT_LE(best, 0.002) << name << " gesture " << gi << " hand " << s << " spc " << e.spc
                                 << " tmp " << e.tmp << " flt " << e.flt << " pwr " << e.pwr
                                 << " rep " << e.rep;
        }
      }
    }
  }
}

}  // namespace
}  // namespace gesturelab::synth
