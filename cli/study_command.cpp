#include "cli/study_command.h"

#include <cstdio>
#include <ostream>

namespace gesturelab::cli {

void printSimulation(const study::SimulationSummary& s, const std::string& db,
                     const study::Observer& observer, std::ostream& out) {
  out << "wrote " << db << ": " << s.participants << " participants (" << s.completed
      << " completed), " << s.trials << " trials, " << s.responses << " responses\n";
  out << "Expected recognition (observer '" << observer.name << "')\n";
  char buf[128];
  std::snprintf(buf, sizeof buf, "  %-9s %9s %10s\n", "dimension", "rate", "direction");
  out << buf;
  for (const study::ExpectationRow& e : study::expectedRecognition(observer)) {
    std::snprintf(buf, sizeof buf, "  %-9s %8.1f%% %9.1f%%\n", e.dimension.c_str(),
                  100 * e.expected_rate, 100 * e.expected_direction_rate);
    out << buf;
  }
}

CLI::App* StudyCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("study", "study databases: simulated participants");
  cmd->require_subcommand(1);
  simulate_ = cmd->add_subcommand(
      "simulate",
      "write a complete study of the paper's design answered by simulated participants");
  simulate_->add_option("--db", db, "the new study database (refuses an existing file)")
      ->required()
      ->type_name("FILE");
  simulate_
      ->add_option(
          "--participants", participants,
          "how many participants (1.." + std::to_string(study::kMaxSimulatedParticipants) + ")")
      ->required()
      ->check(CLI::Range(1, study::kMaxSimulatedParticipants));
  simulate_->add_option("--seed", seed, "seed of the simulation")->capture_default_str();
  simulate_->add_option("--observer", observer, "the observer model (paper)")
      ->capture_default_str();
  return cmd;
}

int StudyCommand::run(std::ostream& out) const {
  study::SimulationOptions so;
  so.participants = participants;
  so.seed = seed;
  so.observer = observer;
  const study::Observer& o = study::observerNamed(observer);
  printSimulation(study::simulate(db, so), db, o, out);
  return 0;
}

}  // namespace gesturelab::cli
