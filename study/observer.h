// The camera observer: a computational participant that sees only what the camera shows of a clip
// — the projected wrist and fingertip tracks, in pixels, exactly the points `gesturelab compare`
// measures (synth/compare.h projectHandPoints) — and answers the study's trials from screen cues
// with calibrated Gaussian noise (docs/study-runner.md, "The camera observer").
//
// The API cannot read a clip's condition: every decision takes HandTracks or the Cues computed
// from them, never a manifest entry, an id or a role. Only expectedRates and calibrate, which
// state what the model is expected to do on a set, take the true dimension of each pair, and they
// use it to count, never to decide.
//
// Model (Thurstone 1927, Case V; Green & Swets 1966): each dimension d has a screen cue c_d (a
// logarithm, so equal ratios are equal differences: Weber's law) and a just-noticeable
// difference jnd_d in the cue's units. Comparing clip A with clip B the observer perceives
// z_d = (c_d(B) - c_d(A)) / jnd_d + sigma * e_d, e_d independent standard normal, and answers the
// dimension with the largest |z_d|, the direction its sign. sigma = 0 is the noise-free observer.
#pragma once

#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace gesturelab::study {

// The points per frame: [hand * 6 + point], hand 0 right, 1 left; point 0 the wrist, 1..5 the
// thumb, index, middle, ring and pinky tips (synth/compare.h kComparedPoints, same order).
inline constexpr std::size_t kTrackPointsPerHand = 6;
inline constexpr std::size_t kTrackPoints = 2 * kTrackPointsPerHand;
// Frames a clip needs for the third derivative (jerk) to exist at all.
inline constexpr std::size_t kMinTrackFrames = 5;
// A hand is away from its rest when its wrist is more than this fraction of the image width from
// its first-frame position: at 4:3 the image spans 1.7 m (synth/camera.h), so 0.03 is about
// 5 cm, compare's rest threshold.
inline constexpr double kRestFractionOfWidth = 0.03;
// A speed peak counts as a stroke when it reaches this fraction of the hand's largest speed.
inline constexpr double kStrokePeakFraction = 0.3;

// What the camera shows of the hands of one clip.
struct HandTracks {
  int width = 0, height = 0;  // px, the image the points are in
  double fps = 0;             // frames per second
  // px, x right, y down, origin at the image's top-left corner.
  std::vector<std::array<std::array<double, 2>, kTrackPoints>> frames;
};

// One screen cue per dimension, in kDimensions order (oac spc tmp flt pwr rep), each defined so
// that it grows with its dimension (docs/study-runner.md, "Screen cues"):
//   oac  ln(fraction of frames with a hand away from rest)                       (activity)
//   spc  ln(mean wrist distance from its rest, px, over the away frames)          (spread)
//   tmp  ln(90th percentile of wrist speed, px/s, away frames)                    (speed)
//   flt  -ln(mean |jerk| / mean speed, 1/s^2, away frames)                        (smoothness)
//   pwr  ln(90th pct |acceleration| / 90th pct speed, 1/s, away frames)
//        + ln(rest fingertip-to-wrist distance / away one)                        (force, fist)
//   rep  ln((1 + speed peaks) / (1 + excursions from rest))                       (strokes per
//                                                                                   gesture)
using Cues = std::array<double, 6>;

// The cues of a clip's tracks. Throws StudyError (subject `tracks`) for fewer than
// kMinTrackFrames frames, a non-positive size or frame rate, or a non-finite point. A clip in
// which no hand leaves its rest gets the activity of one frame and zero speed-derived cues.
Cues screenCues(const HandTracks& tracks);

struct ObserverModel {
  std::string name = "camera";
  // Cue units (see Cues): the cue difference that gives |z| = 1 without noise.
  std::array<double, 6> jnd{};
  double sigma = 1;  // the perceptual noise's sd in jnd units; 0: noise-free
  // P(an attention trial is answered otherwise than it instructs): a lapse rate.
  double attention_lapse = 0;
};

// The camera observer's default model (jnds chosen from the built-in utterances' cue changes,
// sigma 1, attention lapse 0.03; observer.cpp says how).
ObserverModel cameraObserverModel();

// Gaussian draws of the observer: std::mt19937_64's bits (fixed by the standard) turned into
// normals by Box-Muller (Box & Muller 1958), so a seed gives the same answers everywhere.
class ObserverNoise {
 public:
  explicit ObserverNoise(std::uint64_t seed);
  double uniform();  // [0, 1)
  double normal();   // standard normal
 private:
  std::mt19937_64 engine_;
  double spare_ = 0;
  bool has_spare_ = false;
};

struct Choice {
  int dimension = 0;      // index into kDimensions
  bool increase = false;  // the change the observer saw from clip A (first) to clip B (second)
};

// A forced-choice answer: the dimension with the largest perceived |z_d|, its sign.
Choice choose(const ObserverModel& model, const Cues& a, const Cues& b, ObserverNoise& noise);
// The same with the noise given: perceived z_d = (b_d - a_d) / jnd_d + sigma * e[d].
Choice chooseWith(const ObserverModel& model, const Cues& a, const Cues& b,
                  const std::array<double, 6>& e);

// The intents' cue weights (kIntents order: abrupt, vigorous, sluggish; kDimensions order): the
// built-in preset minus the neutral setting (synth/data/presets.xml; oac's neutral 0.5), i.e. the
// direction in which the intent moves each dimension.
const std::array<std::array<double, 6>, 3>& intentWeights();
// Index of `intent` in kIntents; StudyError (subject `intent`) for another name.
int intentIndex(std::string_view intent);

// A ranking answer: the clips' positions, most appropriate for the intent first. The intent score
// of a clip is sum_d w_d (c_d - mean over the clips of c_d) / jnd_d + sigma * |w| * e.
std::vector<int> rank(const ObserverModel& model, int intent, const std::vector<Cues>& clips,
                      ObserverNoise& noise);

// A forced-choice pair as the study shows it, with its true answer (for the expectations only).
struct LabelledPair {
  Cues a, b;
  int dimension = 0;      // the manipulated dimension
  bool increase = false;  // its direction from A to B
};

struct ExpectedRates {
  std::array<double, 6> rate{};            // P(the dimension answered is the one manipulated)
  std::array<double, 6> direction{};       // P(direction right | dimension right); 0 when rate is 0
  double all_rate = 0, all_direction = 0;  // over every pair, equally weighted
  std::array<int, 6> pairs{};              // pairs per dimension
};

// The model's expected rates on `pairs` by Monte Carlo: `draws` noise draws per pair from `seed`
// (the same draws for every model: common random numbers). Throws StudyError for draws < 1.
ExpectedRates expectedRates(const ObserverModel& model, const std::vector<LabelledPair>& pairs,
                            int draws, std::uint64_t seed);

// Fits the model so that the expected rates approach `target` (per dimension), the same draws
// throughout: in each of `iterations` steps ln jnd_d += 3 (rate_d - target_d) (at most 0.5),
// then the jnds are rescaled to the start's geometric mean (their common scale is the noise's
// inverse) and ln sigma += 3 (overall rate - the target's mean over the pairs) (at most 0.5).
// jnds and sigma stay within [1e-3, 1e3] times their start; a dimension without pairs keeps its
// jnd, a noise-free start stays noise-free.
ObserverModel calibrate(const ObserverModel& start, const std::vector<LabelledPair>& pairs,
                        const std::array<double, 6>& target, int iterations, int draws,
                        std::uint64_t seed);

// §6's recognition rates per dimension (the paper observer's diagonal, study/paper_observer.h).
std::array<double, 6> paperRecognitionRates();

}  // namespace gesturelab::study
