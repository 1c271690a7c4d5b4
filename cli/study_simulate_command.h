// `gesturelab study simulate`: simulated participants.
//   --stimuli DIR (--db FILE | --url URL) [--participants N] [--seed S] [--observer camera]
//       through the study runner's HTTP API, answered by the camera observer (study/observer.h):
//       with --db an in-process `study serve` on an ephemeral loopback port over FILE, with --url
//       a running server of the same set. Prints the recognition the observer's noise model
//       expects on the set, then what it answered.
//   [--study FILE] [--stimuli DIR] --db FILE --participants N [--seed S] [--observer paper]
//       the paper observer, which writes a complete database of the definition (or the default
//       study) over the set directly: each participant's trials are the server's
//       (study/simulate.h). The paper observer is the default with --study or without --stimuli.
// docs/study-runner.md, "Simulated participants through the API" and "... without the server".
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "stimuli/manifest.h"
#include "study/observer.h"
#include "study/simulate_http.h"
#include "synth/animation.h"
#include "synth/data_dir.h"

namespace gesturelab::cli {

// The draws per pair and seed of the expected-rate table and the calibration (observer.h).
inline constexpr int kExpectationDraws = 400;
inline constexpr std::uint64_t kExpectationSeed = 1;
inline constexpr int kCalibrationIterations = 40;
// Participants simulated through the API when --participants is not given.
inline constexpr int kDefaultApiParticipants = 10;

// What the camera shows of an animation's hands at width x height px: synth::projectHandPoints
// as the observer's HandTracks.
study::HandTracks handTracks(const synth::Animation& animation, int width, int height);

// What the camera observer sees of a set's clips: each clip re-synthesised from its manifest
// entry (utterance, expressivity; the data directory's lexicon and agent, synthesis seed 1, the
// set's fps — the built-in sets' settings) and projected at the set's video size as `compare`
// measures (synth::projectHandPoints), reduced to its screen cues. One synthesis per input hash.
struct ClipCues {
  std::map<std::string, study::Cues> by_id, by_sha256;
  double seconds = 0;  // wall time of the synthesis and projection
};
// Throws StudyError naming the clip when its utterance is not in the data directory or the
// re-synthesis does not give the manifest's frame count (the set was built with other inputs).
ClipCues clipCues(const stimuli::Manifest& manifest, const synth::DataDir& data);

// The set's forced-choice pairs as the default study shows them: every modified clip with its
// utterance's neutral clip, in both orders, labelled with the manipulation (for the expected
// table only; the observer never sees the labels).
std::vector<study::LabelledPair> labelledPairs(const stimuli::Manifest& manifest,
                                               const ClipCues& cues);

void printExpected(const study::ObserverModel& model, const study::ExpectedRates& rates,
                   std::ostream& out);
// The answers' recognition per dimension (forced-choice trials of a neutral and a modified clip,
// labelled from the manifest) and the ranking's mean rank per intent and role.
void printRecorded(const stimuli::Manifest& manifest, const study::ApiSimulationResult& result,
                   std::ostream& out);

struct ApiSimulationRun {
  std::string stimuli_dir, db, url;
  int participants = kDefaultApiParticipants;
  std::uint64_t seed = 1;
  study::ObserverModel model = study::cameraObserverModel();
  bool calibrate = false;
  int concurrency = study::kDefaultSimulationConcurrency;
};
// The camera observer through the API (the command's --stimuli form, and the demo's study step).
study::ApiSimulationResult simulateWithCamera(const ApiSimulationRun& run,
                                              const synth::DataDir& data, std::ostream& out);

struct StudySimulateCommand {
  std::string stimuli_dir, db, url;
  std::string study_file;  // paper: the study definition; "": the default study of the set
  int participants = 0;
  std::uint64_t seed = 1;
  std::string observer;  // "": camera with --stimuli alone, else paper
  double sigma = study::cameraObserverModel().sigma;
  double attention_lapse = study::cameraObserverModel().attention_lapse;
  bool calibrate = false;
  int concurrency = study::kDefaultSimulationConcurrency;

  // Adds `simulate` to the `study` subcommand.
  CLI::App* add(CLI::App& study);
  bool selected() const { return simulate_ != nullptr && simulate_->parsed(); }
  // Throws study::StudyError (a bad combination of options, an existing file, the server).
  int run(const std::function<synth::DataDir()>& data, std::ostream& out) const;

 private:
  CLI::App* simulate_ = nullptr;
};

}  // namespace gesturelab::cli
