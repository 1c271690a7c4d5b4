// `gesturelab study`: the group of the study subcommands (serve: cli/study_serve_command.h,
// simulate: cli/study_simulate_command.h), and the paper simulation's printout.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "study/simulate.h"

namespace gesturelab::cli {

// Prints the study simulated (the definition's name, the set, the lists), what was written
// (participants, trials, responses, the file) and the observer's expected recognition table over
// the design's dimensions (none without a forced-choice block).
void printSimulation(const study::SimulationSummary& summary, const std::string& db,
                     const study::SimulatedStudy& study, const study::Observer& observer,
                     std::ostream& out);

struct StudyCommand {
  // Adds `study` (its subcommands add themselves to it).
  CLI::App* add(CLI::App& app);
};

}  // namespace gesturelab::cli
