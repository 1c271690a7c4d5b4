// compareAnimations: forward kinematics of every frame of both animations, the 12 hand points
// projected with the renderer's camera, distances averaged over the frames where a hand moves
// (docs/design.md "Visibility").
#include "synth/compare.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "synth/camera.h"
#include "synth/error.h"
#include "synth/features.h"
#include "synth/skeleton.h"
#include "synth/xml_reader.h"

namespace gesturelab::synth {

namespace {

// Per hand ([0] right "r_", [1] left "l_"): the wrist, then the distal phalanges whose end sites
// are the fingertips.
constexpr std::array<const char*, kComparedPointsPerHand> kPointJoints = {
    "wrist", "thumb3", "index3", "middle3", "ring3", "pinky3"};

struct HandPoints {
  // [hand][point]: joint index in the skeleton; point 0 is the wrist joint itself, the others
  // the end site of the joint.
  std::array<std::array<int, kComparedPointsPerHand>, 2> joint{};
};

HandPoints findPoints(const Skeleton& skel, const std::string& label) {
  HandPoints hp;
  for (int h = 0; h < 2; ++h) {
    for (std::size_t p = 0; p < kComparedPointsPerHand; ++p) {
      const std::string name = std::string(h == 0 ? "r_" : "l_") + kPointJoints[p];
      const int j = skel.find(name);
      if (j < 0) {
        throw SynthError("compare: the skeleton of " + label + " has no joint '" + name +
                         "' (the comparison needs both wrists and the distal phalanx of every "
                         "finger)");
      }
      hp.joint[static_cast<std::size_t>(h)][p] = j;
    }
  }
  return hp;
}

// World positions (metres) of the 12 points of one frame: [hand * 6 + point].
std::array<glm::dvec3, kComparedPoints> framePoints(const Animation& anim, const HandPoints& hp,
                                                    std::size_t k, const std::string& label) {
  const AnimationFrame& f = anim.frames[k];
  const std::size_t n = anim.skeleton.joints.size();
  if (f.euler.size() != n) {
    throw SynthError("compare: frame " + std::to_string(k) + " of " + label + " has " +
                     std::to_string(f.euler.size()) + " joint rotations for a skeleton of " +
                     std::to_string(n) + " joints");
  }
  Pose pose;
  pose.root = f.root;
  pose.local.resize(n);
  for (std::size_t j = 0; j < n; ++j) pose.local[j] = eulerZXYToMatrix(f.euler[j]);
  std::vector<glm::dmat3> rot;
  const std::vector<glm::dvec3> pos = forwardKinematics(anim.skeleton, pose, &rot);
  std::array<glm::dvec3, kComparedPoints> out{};
  for (std::size_t h = 0; h < 2; ++h) {
    for (std::size_t p = 0; p < kComparedPointsPerHand; ++p) {
      const auto j = static_cast<std::size_t>(hp.joint[h][p]);
      out[h * kComparedPointsPerHand + p] =
          p == 0 ? pos[j] : pos[j] + rot[j] * anim.skeleton.joints[j].end_site;
    }
  }
  return out;
}

void checkInputs(const Animation& a, const Animation& b, const CompareOptions& o) {
  if (o.width <= 0 || o.height <= 0) {
    throw SynthError("compare: the image size must be positive, got " + std::to_string(o.width) +
                     "x" + std::to_string(o.height));
  }
  if (!std::isfinite(o.rest_threshold) || o.rest_threshold < 0) {
    throw SynthError("compare: the rest threshold must be a finite distance >= 0 m, got " +
                     formatNumber(o.rest_threshold));
  }
  if (a.fps != b.fps) {
    throw SynthError("compare: " + o.label_a + " is at " + std::to_string(a.fps) + " fps but " +
                     o.label_b + " at " + std::to_string(b.fps) +
                     " fps (the animations must have the same frame rate)");
  }
  if (a.frames.empty()) throw SynthError("compare: " + o.label_a + " has no frames");
  if (b.frames.empty()) throw SynthError("compare: " + o.label_b + " has no frames");
  if (a.frames.size() != b.frames.size()) {
    throw SynthError("compare: " + o.label_a + " has " + std::to_string(a.frames.size()) +
                     " frames but " + o.label_b + " has " + std::to_string(b.frames.size()) +
                     " (the animations must have the same length)");
  }
}

}  // namespace

ScreenDifference compareAnimations(const Animation& a, const Animation& b,
                                   const CompareOptions& o) {
  checkInputs(a, b, o);
  const HandPoints pa = findPoints(a.skeleton, o.label_a);
  const HandPoints pb = findPoints(b.skeleton, o.label_b);
  const std::size_t n = a.frames.size();

  ScreenDifference d;
  d.width = o.width;
  d.height = o.height;
  d.rest_threshold = o.rest_threshold;
  d.frames_total = static_cast<int>(n);

  // The rest of each animation: its own first-frame wrist positions (point 0 of each hand).
  const auto rest_a = framePoints(a, pa, 0, o.label_a);
  const auto rest_b = framePoints(b, pb, 0, o.label_b);
  const auto away = [&](const std::array<glm::dvec3, kComparedPoints>& pts,
                        const std::array<glm::dvec3, kComparedPoints>& rest) {
    for (std::size_t h = 0; h < 2; ++h) {
      const std::size_t w = h * kComparedPointsPerHand;
      if (glm::distance(pts[w], rest[w]) > o.rest_threshold) return true;
    }
    return false;
  };

  std::vector<double> frame_px;  // the per-frame 12-point mean, frames compared
  double wrist_sum = 0, hand_sum[2] = {0, 0}, closure_sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const auto qa = framePoints(a, pa, k, o.label_a);
    const auto qb = framePoints(b, pb, k, o.label_b);
    if (!away(qa, rest_a) && !away(qb, rest_b)) continue;
    double all = 0, wrists = 0;
    for (std::size_t h = 0; h < 2; ++h) {
      double hand = 0;
      for (std::size_t p = 0; p < kComparedPointsPerHand; ++p) {
        const std::size_t i = h * kComparedPointsPerHand + p;
        const double px = glm::distance(projectToPixels(qa[i], o.width, o.height),
                                        projectToPixels(qb[i], o.width, o.height));
        hand += px;
        if (p == 0) wrists += px;
      }
      all += hand;
      hand_sum[h] += hand / kComparedPointsPerHand;
      closure_sum += 0.5 * std::abs(b.frames[k].hand_closure[h] - a.frames[k].hand_closure[h]);
    }
    frame_px.push_back(all / kComparedPoints);
    wrist_sum += wrists / 2.0;
  }

  const std::size_t m = frame_px.size();
  d.frames_compared = static_cast<int>(m);
  if (m > 0) {
    double sum = 0;
    for (double v : frame_px) sum += v;
    d.mean_px = sum / m;
    d.wrist_px = wrist_sum / m;
    d.hand_px[0] = hand_sum[0] / m;
    d.hand_px[1] = hand_sum[1] / m;
    d.closure_diff = closure_sum / m;
    std::vector<double> sorted = frame_px;
    std::sort(sorted.begin(), sorted.end());
    // Nearest rank: the smallest value that at least 95 % of the frames do not exceed.
    const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(m)));
    d.p95_px = sorted[std::max<std::size_t>(rank, 1) - 1];
    d.max_px = sorted.back();
  }

  const auto fa = featureList(computeFeatures(a));
  const auto fb = featureList(computeFeatures(b));
  for (std::size_t i = 0; i < fa.size(); ++i)
    d.features.push_back({fa[i].first, fa[i].second, fb[i].second, fb[i].second - fa[i].second});
  return d;
}

std::vector<std::array<glm::dvec2, kComparedPoints>> projectHandPoints(const Animation& anim,
                                                                       int width, int height) {
  if (width <= 0 || height <= 0) {
    throw SynthError("compare: the image size must be positive, got " + std::to_string(width) +
                     "x" + std::to_string(height));
  }
  if (anim.frames.empty()) throw SynthError("compare: the animation has no frames");
  const std::string label = "the animation";
  const HandPoints hp = findPoints(anim.skeleton, label);
  std::vector<std::array<glm::dvec2, kComparedPoints>> out(anim.frames.size());
  for (std::size_t k = 0; k < anim.frames.size(); ++k) {
    const auto q = framePoints(anim, hp, k, label);
    for (std::size_t i = 0; i < kComparedPoints; ++i)
      out[k][i] = projectToPixels(q[i], width, height);
  }
  return out;
}

std::vector<std::string> dimensionFeatures(std::string_view dimension) {
  if (dimension == "oac") return {"gesture_count"};
  if (dimension == "spc") return {"mean_wrist_distance_m", "elbow_lateral_offset_m"};
  if (dimension == "tmp") return {"mean_stroke_duration_s"};
  if (dimension == "flt") return {"retractions", "mean_jerk_mps3"};
  if (dimension == "pwr") return {"peak_acceleration_mps2", "mean_hand_closure", "overshoot_m"};
  if (dimension == "rep") return {"stroke_count", "repetition_travel_m"};
  throw SynthError("unknown expressivity dimension '" + std::string(dimension) +
                   "' (expected oac, spc, tmp, flt, pwr, rep)");
}

}  // namespace gesturelab::synth
