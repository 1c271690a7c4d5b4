// Idle motion (synth/idle.h, docs/design.md "Idle motion"): the same for every expressivity of
// one utterance, seeded, with blinks, nods and amplitudes within their documented rules, and
// never moving a hand by more than about a centimetre.
#include "synth/idle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>
#include <vector>

#include "synth/gesture_planner.h"
#include "synth/interpolator.h"
#include "synth/motor_planner.h"
#include "tests/synth/error_expect.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

using testing::builtinUtteranceNames;
using testing::utterance;

// Expressivity settings far apart on every dimension.
std::vector<Expressivity> settings() {
  std::vector<Expressivity> out(4);
  out[1].oac = 1.0;
  out[1].spc = 1.0;
  out[1].tmp = 1.0;
  out[1].flt = -1.0;
  out[1].pwr = 1.0;
  out[1].rep = -1.0;
  out[2].oac = 0.9;
  out[2].spc = -1.0;
  out[2].tmp = -1.0;
  out[2].flt = 1.0;
  out[2].pwr = -1.0;
  out[2].rep = 1.0;
  out[3].oac = 0.0;  // no gestures at all
  return out;
}

Animation synth(const std::string& name, const Expressivity& e, std::uint64_t seed = 1,
                int fps = 25) {
  const testing::Utterance& u = utterance(name);
  SynthesisOptions o;
  o.seed = seed;
  o.fps = fps;
  return synthesize(u.apml, u.speech, testing::builtinLexicon(), testing::defaultAgent(), e, o);
}

std::size_t joint(const Animation& a, const char* name) {
  const int j = a.skeleton.find(name);
  EXPECT_GE(j, 0) << name;
  return static_cast<std::size_t>(std::max(j, 0));
}

TEST(IdleMotion, IsTheSameForEveryExpressivityOfOneUtterance) {
  for (const std::string& name : builtinUtteranceNames()) {
    SCOPED_TRACE(name);
    const std::vector<Expressivity> es = settings();
    const Animation base = synth(name, es[0]);
    const char* trunk[] = {"pelvis", "spine", "chest", "neck", "head"};
    bool blinked = false;
    for (std::size_t k = 1; k < es.size(); ++k) {
      const Animation other = synth(name, es[k]);
      ASSERT_EQ(other.frames.size(), base.frames.size());
      for (std::size_t f = 0; f < base.frames.size(); ++f) {
        EXPECT_EQ(other.frames[f].blink, base.frames[f].blink) << "frame " << f;
        blinked = blinked || base.frames[f].blink > 0;
        for (const char* j : trunk) {
          EXPECT_EQ(other.frames[f].euler[joint(base, j)], base.frames[f].euler[joint(base, j)])
              << j << " at frame " << f << ", setting " << k;
        }
      }
    }
    // The idle motion is there to compare: the head moves.
    double head_range = 0;
    for (const AnimationFrame& f : base.frames) {
      head_range = std::max(head_range, glm::length(f.euler[joint(base, "head")] -
                                                    base.frames[0].euler[joint(base, "head")]));
    }
    EXPECT_GT(head_range, 0.01) << "rad";
    if (base.duration > kBlinkMaxInterval) {
      EXPECT_TRUE(blinked);
    }
  }
}

TEST(IdleMotion, DifferentSeedsGiveDifferentBlinksAndTheSameSeedTheSame) {
  const testing::Utterance& u = utterance("gurley_brown");
  const Animation a = synth("gurley_brown", {}, 1);
  std::vector<std::string> accents = a.word_accents;
  const IdlePlan p1 = planIdle(u.speech, accents, a.duration, 1);
  const IdlePlan p1again = planIdle(u.speech, accents, a.duration, 1);
  ASSERT_EQ(p1.blinks.size(), p1again.blinks.size());
  for (std::size_t i = 0; i < p1.blinks.size(); ++i)
    EXPECT_EQ(p1.blinks[i].start, p1again.blinks[i].start);
  for (const std::uint64_t seed : {2u, 3u, 17u}) {
    const IdlePlan p = planIdle(u.speech, accents, a.duration, seed);
    ASSERT_FALSE(p.blinks.empty());
    EXPECT_NE(p.blinks.front().start, p1.blinks.front().start) << "seed " << seed;
    // ... and the synthesized blink channel differs too.
    const Animation b = synth("gurley_brown", {}, seed);
    bool differs = false;
    for (std::size_t f = 0; f < a.frames.size(); ++f)
      differs = differs || a.frames[f].blink != b.frames[f].blink;
    EXPECT_TRUE(differs) << "seed " << seed;
  }
  // The utterance's words take part in the seed: another utterance, same seed, other blinks.
  const testing::Utterance& v = utterance("fig2");
  const Animation c = synth("fig2", {}, 1);
  const IdlePlan q = planIdle(v.speech, c.word_accents, 100.0, 1);
  const IdlePlan q1 = planIdle(u.speech, accents, 100.0, 1);
  EXPECT_NE(q.blinks.front().start, q1.blinks.front().start);
}

TEST(IdleMotion, BlinksFollowTheirTimingRules) {
  const testing::Utterance& u = utterance("gurley_brown");
  const std::vector<std::string> accents(u.speech.words.size());
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE(seed);
    const double duration = 40.0;
    const IdlePlan p = planIdle(u.speech, accents, duration, seed);
    ASSERT_GE(p.blinks.size(), static_cast<std::size_t>(duration / kBlinkMaxInterval) - 1);
    EXPECT_GE(p.blinks.front().start, kBlinkFirstMin);
    EXPECT_LE(p.blinks.front().start, kBlinkMaxInterval);
    for (std::size_t i = 0; i < p.blinks.size(); ++i) {
      EXPECT_EQ(p.blinks[i].duration, kBlinkDuration);
      EXPECT_LT(p.blinks[i].start, duration);
      if (i == 0) continue;
      const double gap = p.blinks[i].start - p.blinks[i - 1].start;
      EXPECT_GE(gap, kBlinkMinInterval);
      EXPECT_LE(gap, kBlinkMaxInterval);
      EXPECT_GT(p.blinks[i].start, p.blinks[i - 1].start + p.blinks[i - 1].duration)
          << "a blink starts inside the previous one";
    }
    // The channel: closed only inside a blink, in [0, 1], and at 25 fps every blink shows a
    // frame with the lids (nearly) shut.
    const int fps = 25;
    std::vector<double> peak(p.blinks.size(), 0.0);
    for (int f = 0; f < duration * fps; ++f) {
      const double t = static_cast<double>(f) / fps;
      const double b = idleAt(p, t).blink;
      ASSERT_GE(b, 0.0);
      ASSERT_LE(b, 1.0);
      bool inside = false;
      for (std::size_t i = 0; i < p.blinks.size(); ++i) {
        if (t >= p.blinks[i].start && t <= p.blinks[i].start + p.blinks[i].duration) {
          inside = true;
          peak[i] = std::max(peak[i], b);
        }
      }
      if (!inside) {
        ASSERT_EQ(b, 0.0) << "t = " << t;
      }
    }
    for (std::size_t i = 0; i < peak.size(); ++i) {
      if (p.blinks[i].start + p.blinks[i].duration < duration) {
        EXPECT_GT(peak[i], 0.95) << "blink " << i;
      }
    }
  }
}

TEST(IdleMotion, BlinkAndNodShapes) {
  EXPECT_EQ(blinkClosure(-0.01, kBlinkDuration), 0.0);
  EXPECT_EQ(blinkClosure(kBlinkDuration + 0.01, kBlinkDuration), 0.0);
  EXPECT_EQ(blinkClosure(kBlinkClose + 0.5 * kBlinkShut, kBlinkDuration), 1.0);
  EXPECT_EQ(nodShape(-0.01), 0.0);
  EXPECT_EQ(nodShape(kNodDuration + 0.01), 0.0);
  EXPECT_NEAR(nodShape(kNodRise), 1.0, 1e-12);
  // Monotonic up to the apex (or the shut plateau), then down; never outside [0, 1].
  double last_b = 0, last_n = 0;
  for (int i = 1; i < 400; ++i) {
    const double b = blinkClosure(i * kBlinkDuration / 400, kBlinkDuration);
    const double n = nodShape(i * kNodDuration / 400);
    const double tb = i * kBlinkDuration / 400, tn = i * kNodDuration / 400;
    EXPECT_TRUE(tb <= kBlinkClose ? b >= last_b : tb <= kBlinkClose + kBlinkShut || b <= last_b);
    EXPECT_TRUE(tn <= kNodRise ? n >= last_n : n <= last_n);
    EXPECT_GE(b, 0.0);
    EXPECT_LE(b, 1.0);
    EXPECT_GE(n, 0.0);
    EXPECT_LE(n, 1.0);
    last_b = b;
    last_n = n;
  }
}

TEST(IdleMotion, ANodPeaksNearEachAccentedWordsStress) {
  for (const std::string& name : builtinUtteranceNames()) {
    SCOPED_TRACE(name);
    const Animation a = synth(name, {});
    const std::size_t neck = joint(a, "neck");
    int accented = 0;
    double last_stress = -1e9;
    for (std::size_t w = 0; w < a.speech.words.size(); ++w) {
      const SpokenWord& word = a.speech.words[w];
      if (a.word_accents[w].empty() || !(word.end > word.start)) continue;
      ++accented;
      // The neck carries only the nod. At the nod's apex (kNodRise after its start, 0.04 s after
      // the stressed vowel's onset) the head is flexed by at least this nod's amplitude.
      const double ts = word.stress_time;
      const double apex = ts - kNodLead + kNodRise;
      EXPECT_NEAR(apex, ts, 0.1);
      const auto at_apex = static_cast<std::size_t>(std::lround(apex * a.fps));
      ASSERT_LT(at_apex, a.frames.size());
      EXPECT_GT(a.frames[at_apex].euler[neck].x, 0.9 * kNodNeckShare * 0.8 * kNodAmplitude)
          << "word " << w << " '" << word.text << "'";
      // Where the previous nod is over before this one starts, the flexion peaks at the apex.
      if (ts - last_stress >= kNodDuration) {
        double best = -1, best_t = 0;
        for (const AnimationFrame& f : a.frames) {
          if (f.t < ts - kNodLead || f.t > ts - kNodLead + kNodDuration) continue;
          if (f.euler[neck].x > best) {
            best = f.euler[neck].x;
            best_t = f.t;
          }
        }
        EXPECT_NEAR(best_t, apex, 1.0 / a.fps) << "word " << w << " '" << word.text << "'";
      }
      last_stress = ts;
      // Back (or nearly: a following nod may have begun) within the nod's duration.
      const double back = ts - kNodLead + kNodDuration + 0.02;
      bool next_nod_near = false;
      for (std::size_t v = w + 1; v < a.speech.words.size(); ++v)
        if (!a.word_accents[v].empty() && a.speech.words[v].stress_time - kNodLead < back)
          next_nod_near = true;
      const auto k = static_cast<std::size_t>(std::ceil(back * a.fps));
      if (!next_nod_near && k < a.frames.size()) {
        EXPECT_EQ(a.frames[k].euler[neck].x, 0.0);
      }
    }
    EXPECT_GT(accented, 0) << "the utterance has pitch accents";
    EXPECT_EQ(planIdle(a.speech, a.word_accents, a.duration, 1).nods.size(),
              static_cast<std::size_t>(accented));
  }
}

TEST(IdleMotion, AmplitudesStayWithinTheirBounds) {
  for (const std::string& name : builtinUtteranceNames()) {
    for (const std::uint64_t seed : {1u, 2u, 5u}) {
      SCOPED_TRACE(name + " seed " + std::to_string(seed));
      const Animation a = synth(name, {}, seed);
      const std::size_t neck = joint(a, "neck"), head = joint(a, "head");
      const std::size_t sh[2] = {joint(a, "r_shoulder"), joint(a, "l_shoulder")};
      const std::vector<glm::dvec3> rest = forwardKinematics(a.skeleton, restPose(a.skeleton));
      const std::size_t trunk[] = {joint(a, "pelvis"), joint(a, "spine"), joint(a, "chest")};
      for (const AnimationFrame& f : a.frames) {
        // The trunk keeps still (the renderer caches it while it does not move).
        for (const std::size_t j : trunk) EXPECT_EQ(f.euler[j], glm::dvec3(0.0));
        const double nod_neck = f.euler[neck].x;
        EXPECT_GE(nod_neck, 0.0);
        EXPECT_LE(nod_neck, kNodNeckShare * kNodAmplitudeMax + 1e-12);
        // The head only nods, with the neck (between nods it is still: the renderer's head
        // layer).
        const double head_nod = (1.0 - kNodNeckShare) / kNodNeckShare * nod_neck;
        EXPECT_NEAR(f.euler[head].x, head_nod, 1e-9);
        EXPECT_EQ(f.euler[head].y, 0.0);
        EXPECT_EQ(f.euler[head].z, 0.0);
        EXPECT_GE(f.blink, 0.0);
        EXPECT_LE(f.blink, 1.0);
        for (int s = 0; s < 2; ++s) {
          // Where the hand is above the shoulder the clavicle also lifts for it
          // (docs/design.md "Clavicle"); the breathing alone is bounded elsewhere.
          if (f.wrist[s].y > f.shoulder[s].y - 0.01) continue;
          const glm::dvec3 d = f.shoulder[s] - rest[sh[s]];
          EXPECT_GE(d.y, -1e-6);
          EXPECT_LE(d.y, kBreathShoulderRise + 1e-4);
          EXPECT_LE(std::abs(d.x) + std::abs(d.z), 1e-3) << "the shoulder rises, nothing else";
        }
      }
    }
  }
}

TEST(IdleMotion, BreathingRaisesTheShouldersAFewMillimetres) {
  const Animation a = synth("gurley_brown", {});
  const std::vector<glm::dvec3> rest = forwardKinematics(a.skeleton, restPose(a.skeleton));
  const std::size_t r = joint(a, "r_shoulder");
  double lo = 1, hi = -1;
  for (const AnimationFrame& f : a.frames) {
    lo = std::min(lo, f.shoulder[0].y - rest[r].y);
    hi = std::max(hi, f.shoulder[0].y - rest[r].y);
  }
  ASSERT_GT(a.duration, kBreathPeriod + kBreathPeriodJitter) << "a whole breathing cycle";
  EXPECT_LT(lo, 0.1 * kBreathShoulderRise);
  EXPECT_GT(hi, 0.9 * kBreathShoulderRise);
}

// Idle motion leaves the hands where the gestures put them: the arm IK reaches the same wrist
// targets from the raised shoulders (within ~1 cm where a straight arm cannot quite reach).
TEST(IdleMotion, DoesNotMoveTheHands) {
  IdlePlan still;              // no blinks, no nods ...
  still.breath_period = 1e12;  // ... and no breath within the utterance (phase 0: exhaled)
  for (const std::string& name : builtinUtteranceNames()) {
    for (const Expressivity& e : settings()) {
      SCOPED_TRACE(name);
      const testing::Utterance& u = utterance(name);
      const AgentProfile& agent = testing::defaultAgent();
      const Lexicon& lex = testing::builtinLexicon();
      const MotorPlan motor = buildMotorPlan(planGestures(u.apml, u.speech, lex, agent, e),
                                             lex.rest(), agent, e, u.speech.duration);
      const Skeleton skel = Skeleton::build(agent.body);
      const IdlePlan idle = planIdle(u.speech, std::vector<std::string>(u.speech.words.size(), "x"),
                                     u.speech.duration, 3);
      const auto moving = interpolate(motor, skel, agent, e, 25, u.speech.duration, 1, idle);
      const auto fixed = interpolate(motor, skel, agent, e, 25, u.speech.duration, 1, still);
      ASSERT_EQ(moving.size(), fixed.size());
      double worst = 0;
      for (std::size_t f = 0; f < fixed.size(); ++f) {
        EXPECT_EQ(fixed[f].blink, 0.0);
        for (int s = 0; s < 2; ++s)
          worst = std::max(worst, glm::length(moving[f].wrist[s] - fixed[f].wrist[s]));
      }
      EXPECT_LE(worst, 0.01) << "m";
    }
  }
}

TEST(IdleMotion, BadInputIsAnError) {
  const testing::Utterance& u = utterance("fig2");
  const SynthError e = testing::expectSynthError([&] { planIdle(u.speech, {"Hstar"}, 1.0, 1); },
                                                 "one accent for seven words");
  EXPECT_NE(e.message().find("word accents"), std::string::npos) << e.what();
  const std::vector<std::string> accents(u.speech.words.size());
  testing::expectSynthError([&] { planIdle(u.speech, accents, -1.0, 1); }, "negative duration");
  testing::expectSynthError([&] { planIdle(u.speech, accents, std::nan(""), 1); }, "NaN duration");
  Skeleton bare;
  bare.joints.push_back({"pelvis", -1, {}, {}, ""});
  Pose pose = restPose(bare);
  const SynthError m =
      testing::expectSynthError([&] { applyIdle(bare, IdlePose{}, pose); }, "no neck joint");
  EXPECT_NE(m.message().find("neck"), std::string::npos) << m.what();
}

}  // namespace
}  // namespace gesturelab::synth
