#include "cli/study_command.h"

#include <cstdio>
#include <ostream>
#include <vector>

namespace gesturelab::cli {

void printSimulation(const study::SimulationSummary& s, const std::string& db,
                     const study::SimulatedStudy& study, const study::Observer& observer,
                     std::ostream& out) {
  out << "study '" << study.definition.name << "' over " << study.set.dir << ": "
      << study.design.pairs.size() << " forced-choice pairs in " << study.design.lists
      << " list(s), " << study.design.rankings.size() << " ranking groups\n";
  out << "wrote " << db << ": " << s.participants << " participants (" << s.completed
      << " completed, " << s.attention_ended << " ended by attention checks), " << s.trials
      << " trials, " << s.responses << " responses\n";
  const std::vector<study::ExpectationRow> expected =
      study::expectedRecognition(observer, study::pairsPerDimension(study.design));
  if (expected.empty()) return;  // no forced-choice block
  out << "Expected recognition (observer '" << observer.name << "')\n";
  char buf[128];
  std::snprintf(buf, sizeof buf, "  %-9s %9s %10s\n", "dimension", "rate", "direction");
  out << buf;
  for (const study::ExpectationRow& e : expected) {
    std::snprintf(buf, sizeof buf, "  %-9s %8.1f%% %9.1f%%\n", e.dimension.c_str(),
                  100 * e.expected_rate, 100 * e.expected_direction_rate);
    out << buf;
  }
}

CLI::App* StudyCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "study", "studies: serve one to participants, simulate participants (through its API)");
  cmd->require_subcommand(1);
  return cmd;
}

}  // namespace gesturelab::cli
