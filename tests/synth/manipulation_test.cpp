// The manipulation check: stepping one dimension through -1, -0.5, 0, 0.5, 1
// (oac: 0.1 .. 1) with the others at the agent's neutral values moves its motion feature
// monotonically the intended way on every built-in utterance, and strictly from end to end on
// the paper's Gurley Brown utterance.
#include <gtest/gtest.h>

#include <functional>
#include <sstream>

#include "synth/features.h"
#include "tests/synth/test_support.h"

namespace gesturelab::synth {
namespace {

struct Check {
  const char* dimension;
  const char* feature;
  std::function<double(const MotionFeatures&)> get;
  int direction;  // +1: the feature rises with the dimension, -1: it falls
};

const std::vector<Check>& checks() {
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
      {"pwr", "mean_hand_closure", [](const MotionFeatures& f) { return f.mean_hand_closure; }, +1},
      {"pwr", "overshoot", [](const MotionFeatures& f) { return f.overshoot; }, -1},
      {"rep", "stroke_count", [](const MotionFeatures& f) { return double(f.stroke_count); }, +1},
      {"oac", "gesture_count", [](const MotionFeatures& f) { return double(f.gesture_count); }, +1},
  };
  return c;
}

std::vector<double> steps(const std::string& dim) {
  if (dim == "oac") return {0.1, 0.325, 0.55, 0.775, 1.0};
  return {-1.0, -0.5, 0.0, 0.5, 1.0};
}

class Manipulation : public ::testing::TestWithParam<std::string> {};

TEST_P(Manipulation, EachDimensionMovesItsFeature) {
  const std::string name = GetParam();
  for (const Check& c : checks()) {
    std::vector<double> values;
    std::ostringstream trace;
    for (double v : steps(c.dimension)) {
      Expressivity e = testing::defaultAgent().defaults;
      e[c.dimension] = v;
      values.push_back(c.get(computeFeatures(testing::synthesizeBuiltin(name, e))));
      trace << " " << c.dimension << "=" << v << ":" << values.back();
    }
    for (size_t i = 1; i < values.size(); ++i) {
      const double step = (values[i] - values[i - 1]) * c.direction;
      EXPECT_GE(step, -1e-9) << name << ": " << c.feature << " moves the wrong way;" << trace.str();
    }
    if (name == "gurley_brown") {
      EXPECT_GT((values.back() - values.front()) * c.direction, 0.0)
          << name << ": " << c.feature << " does not change;" << trace.str();
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinUtterances, Manipulation,
                         ::testing::ValuesIn(testing::builtinUtteranceNames()));

}  // namespace
}  // namespace gesturelab::synth
