// Simulated participants through the study runner's HTTP API (`gesturelab study simulate
// --stimuli DIR`): each one does what the participant pages do (docs/study-runner.md, "JSON
// API"): starts a session, reports `play` and `ended` for every clip of a trial (at once, without
// waiting for the clips' durations: the server records when the events arrived, so the answers'
// response times show how fast they were), answers, and at the end fills in the questionnaire.
// The answers come from the camera observer (study/observer.h), which sees each clip only as the
// screen cues of its projected hand tracks, looked up by the SHA-256 in the clip's media URL.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "study/http_client.h"
#include "study/observer.h"

namespace gesturelab::study {

// Simulated participants run at the same time (each its own connection).
inline constexpr int kDefaultSimulationConcurrency = 16;
// Requests a participant may send per trial of its session before the simulation gives up on a
// server that keeps refusing (409s answered by re-reading the trial count towards it).
inline constexpr int kMaxRequestsPerTrial = 40;

struct ApiSimulationOptions {
  int participants = 1;  // 1 .. kMaxSimulatedParticipants
  std::uint64_t seed = 1;
  ObserverModel model = cameraObserverModel();
  int concurrency = kDefaultSimulationConcurrency;
  std::string study_id = "simulate";  // sent as STUDY_ID; PROLIFIC_PID is sim-SEED-NNNNN
};

// One answer a simulated participant sent and the server acknowledged (200, or 409
// already_answered for a retried one).
struct SimulatedAnswer {
  std::string participant;  // the server's participant id
  int trial = 0;
  std::string kind;                  // practice, forced_choice, attention, ranking, ...
  std::vector<std::string> media;    // the clips' SHA-256, in position order
  std::string dimension, direction;  // forced choice, practice, attention
  std::vector<int> order;            // ranking: positions, most appropriate first
  std::string intent;                // ranking
};

struct ApiSimulationResult {
  int participants = 0;
  int completed = 0;        // reached the done page with every trial answered
  int attention_ended = 0;  // ended by the server after failed attention checks
  int conflicts = 0;        // 409 answers handled (already_answered, not_current_trial, ...)
  std::int64_t requests = 0;
  std::vector<SimulatedAnswer> answers;  // by participant, then trial
};

// Runs the participants against the server at `url`. `cues` maps a clip's SHA-256 (its media
// URL's name) to its screen cues. Throws StudyError naming the trial when the server shows a
// clip `cues` lacks, answers with an unexpected status, or cannot be reached.
ApiSimulationResult simulateThroughApi(const ServerUrl& url,
                                       const std::map<std::string, Cues>& cues,
                                       const ApiSimulationOptions& options);

}  // namespace gesturelab::study
