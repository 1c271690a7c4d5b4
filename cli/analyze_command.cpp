#include "cli/analyze_command.h"

#include <filesystem>
#include <ostream>

#include "analysis/database.h"
#include "analysis/report.h"
#include "cli/study_command.h"
#include "study/simulate.h"

namespace gesturelab::cli {

CLI::App* AnalyzeCommand::add(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "analyze",
      "recognition tables, confusion matrix and ranking statistics of a study database, with a "
      "Markdown, HTML and CSV report");
  cmd->add_option("--db", db, "the study database (SQLite, opened read-only)")
      ->required()
      ->type_name("FILE");
  cmd->add_option("--out", out, "the report directory (created, or its files replaced)")
      ->required()
      ->type_name("DIR");
  cmd->add_flag("--include-incomplete", include_incomplete,
                "keep participants who did not complete the study");
  cmd->add_option("--max-failed-checks", max_failed_checks,
                  "leave out participants who failed more attention checks than this")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--bootstrap", bootstrap, "participant bootstrap resamples (0 = off)")
      ->capture_default_str();
  cmd->add_option("--seed", seed, "seed of the bootstrap's resampling")->capture_default_str();
  return cmd;
}

int AnalyzeCommand::run(std::ostream& os) const {
  const analysis::StudyData data = analysis::readStudy(db);
  analysis::AnalysisOptions options;
  options.include_incomplete = include_incomplete;
  options.max_failed_checks = max_failed_checks;
  options.bootstrap_resamples = bootstrap;
  options.seed = seed;
  const analysis::Analysis a = analysis::analyze(data, options);
  const std::vector<analysis::ReportFile> files = analysis::renderReport(data, a);
  analysis::writeReport(out, files);
  os << analysis::recognitionTable(data, a) << "\nreport: " << out << "/report.html (" << out
     << "/report.md and " << files.size() - 2 << " CSV files)\n";
  return 0;
}

void demoStudy(const std::string& out_dir, std::ostream& os) {
  namespace fs = std::filesystem;
  fs::create_directories(out_dir);
  const std::string db = (fs::path(out_dir) / "study.sqlite").string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db + suffix);  // the demo's own
  study::SimulationOptions so;
  so.participants = kDemoParticipants;
  so.seed = kDemoSeed;
  os << "\nSimulated study: " << so.participants << " participants, the paper observer\n";
  printSimulation(study::simulate(db, so), db, study::observerNamed(so.observer), os);
  AnalyzeCommand ac;
  ac.db = db;
  ac.out = (fs::path(out_dir) / "report").string();
  os << "\n";
  ac.run(os);
}

}  // namespace gesturelab::cli
