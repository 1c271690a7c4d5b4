// `gesturelab study simulate --db FILE --participants N [--seed S] [--observer paper]`: a study
// database of simulated participants (study/simulate.h). The study runner's `study serve` and
// `study export` will join it here.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <iosfwd>
#include <string>

#include "study/simulate.h"

namespace gesturelab::cli {

// Prints what was written (participants, trials, responses, the file) and the observer's
// expected recognition table.
void printSimulation(const study::SimulationSummary& summary, const std::string& db,
                     const study::Observer& observer, std::ostream& out);

struct StudyCommand {
  std::string db;
  int participants = 0;
  std::uint64_t seed = 1;
  std::string observer = "paper";

  // Adds `study` and its `simulate` subcommand.
  CLI::App* add(CLI::App& app);
  // Throws study::StudyError (an existing file, a bad option).
  int run(std::ostream& out) const;

 private:
  CLI::App* simulate_ = nullptr;
};

}  // namespace gesturelab::cli
