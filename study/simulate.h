// Simulated participants without the HTTP server: a complete study database of a study
// definition over a built stimulus set, answered by a documented observer model
// (study/paper_observer.h), for the tests, the demo's analysis and power analysis before any
// person has taken part (docs/design.md, "Simulated participants: the paper observer").
//
// The study is resolved as `gesturelab study serve` resolves it (the definition, or the default
// study of the set; the set loaded and checked by loadStimulusSet; the design by
// designFromDefinition, with the server's errors), and each participant gets exactly the trials
// the server would give them: the least-filled list counting held slots as the server does
// (docs/study-runner.md, "Slot hold"; the simulation's own clock) and planTrials(design, list,
// seed). The database is the server's: the schema tables with every entry of the set in
// `stimuli` (model included), and the runner's runner_info (the definition), sessions (the
// lists) and session_ends (sessions ended by failed attention checks).
#pragma once

#include <cstdint>
#include <string>

#include "study/definition.h"
#include "study/manifest.h"
#include "study/paper_observer.h"
#include "study/randomise.h"

namespace gesturelab::study {

inline constexpr int kMaxSimulatedParticipants = 100000;

// A study as the server runs it: its definition, its set and the design of the two.
struct SimulatedStudy {
  StudyDefinition definition;
  StimulusSet set;
  StudyDesign design;
};

// The study of `study_file` (a definition; empty: the default study of the set, one list) over
// `stimuli_dir` (empty when the definition names its set), with the server's checks and errors:
// StudyError naming --stimuli when the set is given twice or not at all, the manifest and field
// of a malformed set, FILE:LINE of a definition the set cannot satisfy.
SimulatedStudy loadSimulatedStudy(const std::string& study_file, const std::string& stimuli_dir);

struct SimulationOptions {
  int participants = 0;  // 1 .. kMaxSimulatedParticipants
  std::uint64_t seed = 1;
  std::string observer = "paper";
};

struct SimulationSummary {
  int participants = 0;
  int completed = 0;
  int attention_ended = 0;  // sessions ended by failed attention checks
  std::int64_t trials = 0;
  std::int64_t responses = 0;
};

// Writes a new study database at `db_path` (all or nothing, study::createComplete; refuses an
// existing file). Deterministic for the study and options: the same bytes of every table on
// every platform (the random draws are explicit, formats of numbers fixed).
SimulationSummary simulate(const std::string& db_path, const SimulatedStudy& study,
                           const SimulationOptions& options);

// The forced-choice pairs of the design per dimension (kDimensions order): the weights of the
// expected recognition table (every list has each dimension's pairs within one of each other).
std::array<int, 6> pairsPerDimension(const StudyDesign& design);

}  // namespace gesturelab::study
