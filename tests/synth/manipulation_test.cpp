// The manipulation check: stepping one dimension through -1, -0.5, 0, 0.5, 1 (oac: 0.1 .. 1)
// with the others at the agent's neutral values moves its motion features monotonically the
// intended way on every built-in utterance; and each dimension's end values (-1 and +1; oac 0.2
// and 1) move its main feature strictly away from neutral in the intended direction, both ways.
#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "synth/compare.h"
#include "synth/features.h"
#include "synth/gesture_planner.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

struct Check {
  const char* dimension;
  const char* feature;
  std::function<double(const MotionFeatures&)> get;
  int direction;       // +1: the feature rises with the dimension, -1: it falls
  double from = -1.0;  // the monotonicity is checked over the steps >= from
};

const std::vector<Check>& monotoneChecks() {
  static const std::vector<Check> c = {
      {"spc", "mean_wrist_distance", [](const MotionFeatures& f) { return f.mean_wrist_distance; },
       +1},
      {"spc", "elbow_lateral_offset",
       [](const MotionFeatures& f) { return f.elbow_lateral_offset; }, +1},
      {"tmp", "mean_stroke_duration",
       [](const MotionFeatures& f) { return f.mean_stroke_duration; }, -1},
      {"flt", "retractions", [](const MotionFeatures& f) { return double(f.retractions); }, -1},
      {"flt", "mean_jerk", [](const MotionFeatures& f) { return f.mean_jerk; }, -1},
      {"pwr", "peak_acceleration", [](const MotionFeatures& f) { return f.peak_acceleration; }, +1},
      // Weak power relaxes open hands into a slight curl (docs/design.md "PWR"), so hand closure
      // rises with power only from 0 up; below 0 the relaxed hand is checked by its own test.
      {"pwr", "mean_hand_closure", [](const MotionFeatures& f) { return f.mean_hand_closure; }, +1,
       0.0},
      // "Tense movements should exhibit less overshoot" (§5.3) is checked from 0 up: a weak
      // stroke is slower, and arriving slower it overshoots less in metres even though its
      // stroke-end tension and bias let it overshoot more (docs/design.md "PWR").
      {"pwr", "overshoot", [](const MotionFeatures& f) { return f.overshoot; }, -1, 0.0},
      {"rep", "stroke_count", [](const MotionFeatures& f) { return double(f.stroke_count); }, +1},
      {"rep", "repetition_travel", [](const MotionFeatures& f) { return f.repetition_travel; }, +1},
      {"oac", "gesture_count", [](const MotionFeatures& f) { return double(f.gesture_count); }, +1},
  };
  return c;
}

// Each dimension's main feature, which must move strictly in both directions.
const std::vector<Check>& strictChecks() {
  static const std::vector<Check> c = {
      {"oac", "gesture_count", [](const MotionFeatures& f) { return double(f.gesture_count); }, +1},
      {"spc", "mean_wrist_distance", [](const MotionFeatures& f) { return f.mean_wrist_distance; },
       +1},
      {"tmp", "mean_stroke_duration",
       [](const MotionFeatures& f) { return f.mean_stroke_duration; }, -1},
      {"flt", "mean_jerk", [](const MotionFeatures& f) { return f.mean_jerk; }, -1},
      {"pwr", "peak_acceleration", [](const MotionFeatures& f) { return f.peak_acceleration; }, +1},
      {"rep", "repetition_travel", [](const MotionFeatures& f) { return f.repetition_travel; }, +1},
  };
  return c;
}

std::vector<double> steps(const std::string& dim) {
  if (dim == "oac") return {0.1, 0.325, 0.55, 0.775, 1.0};
  return {-1.0, -0.5, 0.0, 0.5, 1.0};
}

MotionFeatures featuresWith(const std::string& utterance, const std::string& dim, double v) {
  Expressivity e = testing::defaultAgent().defaults;
  e[dim] = v;
  return computeFeatures(testing::synthesizeBuiltin(utterance, e));
}

// Whether raising oac above the agent's value can add a gesture at all: some tag that a
// prototype matches has an intensity above it (the paper's Fig. 2 has none: both its tags are
// at 0.4, so every oac from 0.4 up makes the same gesture).
bool hasTagAbove(const std::string& utterance, double oac) {
  const Apml& apml = testing::utterance(utterance).apml;
  for (const ApmlTag& tag : apml.tags)
    if (tag.intensity > oac && testing::builtinLexicon().match(tag) != nullptr) return true;
  return false;
}

class Manipulation : public ::testing::TestWithParam<std::string> {};

TEST_P(Manipulation, EachDimensionMovesItsFeaturesMonotonically) {
  const std::string name = GetParam();
  for (const Check& c : monotoneChecks()) {
    std::vector<double> values;
    std::ostringstream trace;
    for (double v : steps(c.dimension)) {
      if (v < c.from) continue;
      values.push_back(c.get(featuresWith(name, c.dimension, v)));
      trace << " " << c.dimension << "=" << v << ":" << values.back();
    }
    for (size_t i = 1; i < values.size(); ++i) {
      const double step = (values[i] - values[i - 1]) * c.direction;
      EXPECT_GE(step, -1e-9) << name << ": " << c.feature << " moves the wrong way;" << trace.str();
    }
  }
}

TEST_P(Manipulation, BothEndsMoveTheMainFeatureStrictlyAwayFromNeutral) {
  const std::string name = GetParam();
  const Expressivity neutral = testing::defaultAgent().defaults;
  for (const Check& c : strictChecks()) {
    const std::string dim = c.dimension;
    const double base = c.get(featuresWith(name, dim, neutral[dim]));
    const double low = dim == "oac" ? 0.2 : -1.0;
    const double lo = c.get(featuresWith(name, dim, low));
    const double hi = c.get(featuresWith(name, dim, 1.0));
    const std::string trace = " (" + dim + "=" + std::to_string(low) + ": " + std::to_string(lo) +
                              ", neutral: " + std::to_string(base) + ", " + dim +
                              "=1: " + std::to_string(hi) + ")";
    EXPECT_GT((base - lo) * c.direction, 0.0)
        << name << ": " << c.feature << " does not move at the low end" << trace;
    if (dim == "oac" && !hasTagAbove(name, neutral.oac)) {
      EXPECT_EQ(hi, base) << name << ": no tag above the neutral oac, yet " << c.feature
                          << " changes" << trace;
      continue;
    }
    EXPECT_GT((hi - base) * c.direction, 0.0)
        << name << ": " << c.feature << " does not move at the high end" << trace;
  }
}

// A participant must be able to see each manipulation: every dimension's end values differ from
// neutral on screen (the mean projected distance of the wrists and fingertips at 640x480 under
// the renderer's camera, synth/compare.h) by at least 5 px; power may show it through the hand
// shape instead, a mean closure change of at least 0.15.
TEST_P(Manipulation, BothEndsAreVisibleOnScreen) {
  const std::string name = GetParam();
  const Expressivity neutral = testing::defaultAgent().defaults;
  const Animation base = testing::synthesizeBuiltin(name, neutral);
  for (const std::string_view dim_view : Expressivity::kNames) {
    const std::string dim(dim_view);
    for (double v : {dim == "oac" ? 0.2 : -1.0, 1.0}) {
      Expressivity e = neutral;
      e[dim] = v;
      const ScreenDifference d = compareAnimations(base, testing::synthesizeBuiltin(name, e));
      const std::string what = name + " " + dim + "=" + std::to_string(v) + ": " +
                               std::to_string(d.mean_px) + " px, closure " +
                               std::to_string(d.closure_diff);
      if (dim == "oac" && v > neutral.oac && !hasTagAbove(name, neutral.oac)) {
        EXPECT_EQ(d.mean_px, 0.0) << what;  // nothing to add: the same gestures
        continue;
      }
      const bool visible = d.mean_px >= 5.0 || (dim == "pwr" && d.closure_diff >= 0.15);
      EXPECT_TRUE(visible) << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinUtterances, Manipulation,
                         ::testing::ValuesIn(testing::builtinUtteranceNames()));

}  // namespace
}  // namespace gesturelab::synth
