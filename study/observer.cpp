// The camera observer (study/observer.h; docs/study-runner.md, "The camera observer").
#include "study/observer.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "study/error.h"
#include "study/paper_observer.h"

namespace gesturelab::study {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct Vec {
  double x = 0, y = 0;
};
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y}; }
double norm(Vec v) { return std::hypot(v.x, v.y); }

Vec point(const HandTracks& t, std::size_t k, std::size_t h, std::size_t p) {
  const auto& q = t.frames[k][h * kTrackPointsPerHand + p];
  return {q[0], q[1]};
}

// The q-quantile (nearest rank) of `v`, 0 for an empty one.
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::max<std::size_t>(rank, 1) - 1];
}

double mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// ln of a ratio of non-negative quantities, both floored at `floor` so that a still clip gives a
// finite cue.
double logRatio(double num, double den, double floor) {
  return std::log(std::max(num, floor)) - std::log(std::max(den, floor));
}

}  // namespace

Cues screenCues(const HandTracks& t) {
  const std::size_t n = t.frames.size();
  if (t.width <= 0 || t.height <= 0 || !(t.fps > 0) || !std::isfinite(t.fps))
    throw StudyError("tracks", "the image size and frame rate must be positive, got " +
                                   std::to_string(t.width) + "x" + std::to_string(t.height) +
                                   " at " + std::to_string(t.fps) + " fps");
  if (n < kMinTrackFrames)
    throw StudyError("tracks", "a clip needs at least " + std::to_string(kMinTrackFrames) +
                                   " frames, got " + std::to_string(n));
  for (std::size_t k = 0; k < n; ++k)
    for (const auto& q : t.frames[k])
      if (!std::isfinite(q[0]) || !std::isfinite(q[1]))
        throw StudyError("tracks", "frame " + std::to_string(k) + " has a non-finite point");

  const double fps = t.fps;
  const double threshold = kRestFractionOfWidth * t.width;  // px
  std::vector<double> speeds, accels, jerks, reach, spread;
  double rest_spread = 0;
  int moving_frames = 0, peaks = 0, excursions = 0;
  std::array<std::vector<char>, 2> away;
  for (std::size_t h = 0; h < 2; ++h) {
    const Vec rest = point(t, 0, h, 0);
    for (std::size_t p = 1; p < kTrackPointsPerHand; ++p)
      rest_spread += norm(point(t, 0, h, p) - rest) / (2.0 * (kTrackPointsPerHand - 1));
    away[h].resize(n);
    for (std::size_t k = 0; k < n; ++k) away[h][k] = norm(point(t, k, h, 0) - rest) > threshold;
  }
  for (std::size_t k = 0; k < n; ++k) moving_frames += (away[0][k] || away[1][k]) ? 1 : 0;

  for (std::size_t h = 0; h < 2; ++h) {
    const Vec rest = point(t, 0, h, 0);
    const auto w = [&](std::size_t k) { return point(t, k, h, 0); };
    std::vector<double> hand_speed(n, 0.0);  // central differences, px/s; 0 at the ends
    for (std::size_t k = 1; k + 1 < n; ++k) hand_speed[k] = norm(w(k + 1) - w(k - 1)) * fps / 2;
    double top = 0;
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0 && away[h][k] && !away[h][k - 1]) ++excursions;
      if (!away[h][k]) continue;
      reach.push_back(norm(w(k) - rest));
      double tips = 0;
      for (std::size_t p = 1; p < kTrackPointsPerHand; ++p) tips += norm(point(t, k, h, p) - w(k));
      spread.push_back(tips / (kTrackPointsPerHand - 1));
      top = std::max(top, hand_speed[k]);
      if (k >= 1 && k + 1 < n) {
        speeds.push_back(hand_speed[k]);
        const Vec a{w(k + 1).x - 2 * w(k).x + w(k - 1).x, w(k + 1).y - 2 * w(k).y + w(k - 1).y};
        accels.push_back(norm(a) * fps * fps);
      }
      if (k >= 1 && k + 2 < n) {
        const Vec j{w(k + 2).x - 3 * w(k + 1).x + 3 * w(k).x - w(k - 1).x,
                    w(k + 2).y - 3 * w(k + 1).y + 3 * w(k).y - w(k - 1).y};
        jerks.push_back(norm(j) * fps * fps * fps);
      }
    }
    // Strokes: local maxima of the wrist's speed while away, reaching kStrokePeakFraction of its
    // largest speed.
    for (std::size_t k = 1; k + 1 < n; ++k)
      if (away[h][k] && hand_speed[k] >= kStrokePeakFraction * top && top > 0 &&
          hand_speed[k] > hand_speed[k - 1] && hand_speed[k] >= hand_speed[k + 1])
        ++peaks;
  }

  // Floors: a still clip (no frame away from rest) gets finite cues; 1 px/s (px/s^2, px/s^3) is
  // below anything a viewer could see move.
  constexpr double kFloor = 1;
  const double p90_speed = std::max(quantile(speeds, 0.9), kFloor);
  Cues c{};
  c[0] = std::log(std::max(moving_frames, 1) / static_cast<double>(n));
  c[1] = std::log(std::max(mean(reach), threshold));
  c[2] = std::log(p90_speed);
  c[3] = -logRatio(mean(jerks), mean(speeds), kFloor);
  c[4] = logRatio(quantile(accels, 0.9), p90_speed, kFloor) +
         (spread.empty() ? 0 : logRatio(rest_spread, mean(spread), 1e-9));
  c[5] = std::log((1.0 + peaks) / (1.0 + excursions));
  return c;
}

ObserverModel cameraObserverModel() {
  ObserverModel m;
  m.name = "camera";
  // Chosen (cue units, observer.h Cues) from the cue changes of the single-dimension pairs of the
  // built-in utterances at 320x240: about a third of what a +-1 change moves its own cue (spc
  // moves its cue by 0.03..0.13, tmp by 0.15..0.2), larger where the cue also moves with other
  // dimensions (flt, pwr move with tmp and rep by up to 0.9). sigma 1: a jnd is the difference
  // seen at d' = 1 (Thurstone Case V). `gesturelab study simulate --calibrate` refits the jnds and
  // sigma on a set to §6's rates (docs/study-runner.md, "The camera observer").
  m.jnd = {0.3, 0.03, 0.1, 0.5, 0.4, 0.3};
  m.sigma = 1;
  m.attention_lapse = 0.03;
  return m;
}

ObserverNoise::ObserverNoise(std::uint64_t seed) : engine_(seed) {}

double ObserverNoise::uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

double ObserverNoise::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller: u1 in (0, 1] so that the logarithm is finite.
  const double u1 = 1.0 - uniform(), u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(kTwoPi * u2);
  has_spare_ = true;
  return r * std::cos(kTwoPi * u2);
}

Choice chooseWith(const ObserverModel& m, const Cues& a, const Cues& b,
                  const std::array<double, 6>& e) {
  Choice best;
  double best_abs = -1;
  for (int d = 0; d < 6; ++d) {
    const double z = (b[d] - a[d]) / m.jnd[d] + m.sigma * e[d];
    if (std::abs(z) > best_abs) {
      best_abs = std::abs(z);
      best = {d, z > 0};
    }
  }
  return best;
}

Choice choose(const ObserverModel& m, const Cues& a, const Cues& b, ObserverNoise& noise) {
  std::array<double, 6> e{};
  for (double& v : e) v = noise.normal();
  return chooseWith(m, a, b, e);
}

const std::array<std::array<double, 6>, 3>& intentWeights() {
  //                                                      oac   spc   tmp   flt   pwr   rep
  static const std::array<std::array<double, 6>, 3> w = {{{0.0, 0.0, 1.0, -1.0, 1.0, -1.0},
                                                          {0.4, 0.7, 0.6, 0.3, 0.8, 0.5},
                                                          {-0.2, -0.5, -0.8, 0.5, -0.7, -0.5}}};
  return w;
}

int intentIndex(std::string_view intent) {
  for (std::size_t i = 0; i < kIntents.size(); ++i)
    if (kIntents[i] == intent) return static_cast<int>(i);
  throw StudyError("intent", "unknown intent '" + std::string(intent) +
                                 "' (expected abrupt, vigorous or sluggish)");
}

std::vector<int> rank(const ObserverModel& m, int intent, const std::vector<Cues>& clips,
                      ObserverNoise& noise) {
  const auto& w = intentWeights().at(static_cast<std::size_t>(intent));
  double w_norm = 0;
  for (double v : w) w_norm += v * v;
  w_norm = std::sqrt(w_norm);
  Cues centre{};
  for (const Cues& c : clips)
    for (int d = 0; d < 6; ++d) centre[d] += c[d] / static_cast<double>(clips.size());
  std::vector<double> score;
  for (const Cues& c : clips) {
    double s = 0;
    for (int d = 0; d < 6; ++d) s += w[d] * (c[d] - centre[d]) / m.jnd[d];
    score.push_back(s + m.sigma * w_norm * noise.normal());
  }
  std::vector<int> order(clips.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int i, int j) { return score[i] > score[j]; });
  return order;
}

ExpectedRates expectedRates(const ObserverModel& m, const std::vector<LabelledPair>& pairs,
                            int draws, std::uint64_t seed) {
  if (draws < 1)
    throw StudyError("draws", "at least one draw per pair, got " + std::to_string(draws));
  ExpectedRates r;
  std::array<double, 6> right{}, both{};
  double all_right = 0, all_both = 0;
  ObserverNoise noise(seed);
  for (const LabelledPair& p : pairs) {
    int n_right = 0, n_both = 0;
    for (int k = 0; k < draws; ++k) {
      std::array<double, 6> e{};
      for (double& v : e) v = noise.normal();
      const Choice c = chooseWith(m, p.a, p.b, e);
      if (c.dimension != p.dimension) continue;
      ++n_right;
      if (c.increase == p.increase) ++n_both;
    }
    const double pr = static_cast<double>(n_right) / draws,
                 pb = static_cast<double>(n_both) / draws;
    right[p.dimension] += pr;
    both[p.dimension] += pb;
    all_right += pr;
    all_both += pb;
    ++r.pairs[p.dimension];
  }
  for (int d = 0; d < 6; ++d) {
    if (r.pairs[d] == 0) continue;
    r.rate[d] = right[d] / r.pairs[d];
    r.direction[d] = right[d] > 0 ? both[d] / right[d] : 0;
  }
  if (!pairs.empty()) r.all_rate = all_right / static_cast<double>(pairs.size());
  r.all_direction = all_right > 0 ? all_both / all_right : 0;
  return r;
}

ObserverModel calibrate(const ObserverModel& start, const std::vector<LabelledPair>& pairs,
                        const std::array<double, 6>& target, int iterations, int draws,
                        std::uint64_t seed) {
  constexpr double kGain = 3.0;       // ln change per unit of rate error
  constexpr double kMaxStep = 0.5;    // ln change per iteration at most
  constexpr double kMaxFactor = 1e3;  // how far a jnd or sigma may move from its start
  ObserverModel m = start;
  std::vector<int> fitted;
  double target_mean = 0;
  const ExpectedRates first = expectedRates(m, pairs, 1, seed);
  for (int d = 0; d < 6; ++d)
    if (first.pairs[d] > 0) {
      fitted.push_back(d);
      target_mean += target[d] * first.pairs[d] / static_cast<double>(pairs.size());
    }
  if (fitted.empty()) return m;
  const auto logMean = [&](const ObserverModel& x) {
    double s = 0;
    for (int d : fitted) s += std::log(x.jnd[d]);
    return s / static_cast<double>(fitted.size());
  };
  const double start_log_mean = logMean(start);
  for (int it = 0; it < iterations; ++it) {
    const ExpectedRates r = expectedRates(m, pairs, draws, seed);
    // The jnds' ratios set which dimension is answered; their common scale is sigma's inverse,
    // so it is held fixed and sigma fits the overall rate instead.
    for (int d : fitted)
      m.jnd[d] *= std::exp(std::clamp(kGain * (r.rate[d] - target[d]), -kMaxStep, kMaxStep));
    const double shift = std::exp(start_log_mean - logMean(m));
    for (int d : fitted)
      m.jnd[d] = std::clamp(m.jnd[d] * shift, start.jnd[d] / kMaxFactor, start.jnd[d] * kMaxFactor);
    if (start.sigma > 0)
      m.sigma = std::clamp(
          m.sigma * std::exp(std::clamp(kGain * (r.all_rate - target_mean), -kMaxStep, kMaxStep)),
          start.sigma / kMaxFactor, start.sigma * kMaxFactor);
  }
  return m;
}

std::array<double, 6> paperRecognitionRates() {
  std::array<double, 6> r{};
  for (int d = 0; d < 6; ++d) r[d] = paperObserver().confusion[d][d];
  return r;
}

}  // namespace gesturelab::study
